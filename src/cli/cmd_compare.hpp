#pragma once
#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>

#include "lvsim/io/compare.hpp"

namespace lvsim {

// `lvsim compare A.h5 B.h5 [--vars a,b,c] [--tol X] [--csv FILE] [--h5 FILE] [--exclude-events DT]
//  [--reference a|b] [--t-min T] [--t-max T]`: table on stdout; exit 0 when every max_rel_peak <= tol
// (or no tol), 1 when exceeded, 2 on input errors.
void addCompareCommand(CLI::App& app, int argc, char** argv);

// 0 without tol or when every variable is within it; else 1, naming each offender on `err`.
int compareExitCode(const CompareResult& r, std::optional<double> tol, std::ostream& err);

}  // namespace lvsim
