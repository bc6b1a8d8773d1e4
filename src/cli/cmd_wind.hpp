#pragma once
// `lvsim wind`: build a wind profile (synthetic, reversed shear or measured) and print or write it, or
// alpha_w(t) along a reference trajectory, as CSV.
#include <CLI/CLI.hpp>

namespace lvsim {
// Registers the `wind` subcommand on app. Errors in its inputs print one line on stderr and exit 1.
void addWindCommand(CLI::App& app);
}  // namespace lvsim
