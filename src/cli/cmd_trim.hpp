#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace lvsim {

// `lvsim trim CASE.toml [--times T1,T2,... | --every DT] [--kind full|drift] [--drift Y]
//  [--drift-rate V] -o trim.h5` (docs/trim.md)
void addTrimCommand(CLI::App& app, int argc, char** argv);

// The frozen times of `lvsim trim` and `lvsim linearize`: the given list, a grid every `every`
// seconds from the first node, or (neither) the vehicle's nodes. Throws InputError(case_file,
// "--times" or "--every", ...) on a time outside [nodes.front(), nodes.back()] or an unordered list.
std::vector<double> frozenTimes(const std::string& case_file, const std::vector<double>& nodes,
                                const std::vector<double>& times, double every);

}  // namespace lvsim
