#pragma once
// The lvsim command line: one CLI11 program with subcommands (data, run, compare, wind, ...).
namespace lvsim {
// Parses argv, runs the chosen subcommand; returns the process exit code. Never throws.
int runCli(int argc, char** argv);
}  // namespace lvsim
