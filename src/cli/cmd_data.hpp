#pragma once
#include <CLI/CLI.hpp>

namespace lvsim {
// `lvsim data VEHICLE.toml -o coeffs.h5 [--listing FILE] [--variant resolved|1967-literal]`
void addDataCommand(CLI::App& app, int argc, char** argv);
}  // namespace lvsim
