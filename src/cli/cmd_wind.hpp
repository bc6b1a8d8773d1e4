#pragma once
// `lvsim wind`: build a wind profile (synthetic, reversed shear or measured) and print or write it, or
// alpha_w(t) along a reference trajectory (a CSV or a vehicle description), as CSV and optionally HDF5.
#include <CLI/CLI.hpp>

namespace lvsim {
// Registers the `wind` subcommand on app. Errors in its inputs print one line on stderr and exit 1.
// argc/argv go into the HDF5 file's provenance (command line).
void addWindCommand(CLI::App& app, int argc = 0, char** argv = nullptr);
}  // namespace lvsim
