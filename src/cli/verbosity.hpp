#pragma once
// -q / -v of every subcommand (`lvsim [-q|-v] SUB ...` or `lvsim SUB ... -q`): one process-wide
// level, set once by the command line before a subcommand runs. Errors are printed at every level.
#include <CLI/CLI.hpp>

namespace lvsim {

enum class Verbosity { quiet, normal, verbose };

Verbosity verbosity();
// Adds -q,--quiet and -v,--verbose to `app` and to each of its subcommands (call after they exist).
void addVerbosityFlags(CLI::App& app);

}  // namespace lvsim
