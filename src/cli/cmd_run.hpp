#pragma once
#include <CLI/CLI.hpp>

namespace lvsim {
// `lvsim run CASE.toml -o run.h5 [--solver cvode|rkg] [--dt H] [--rtol X] [--breakpoints P]`
void addRunCommand(CLI::App& app, int argc, char** argv);
}  // namespace lvsim
