#pragma once
#include <CLI/CLI.hpp>

namespace lvsim {

// `lvsim linearize CASE.toml [--times T1,T2,... | --every DT] [--omega-min W] [--omega-max W]
//  [--points N] -o lin.h5` (docs/linear-analysis.md)
void addLinearizeCommand(CLI::App& app, int argc, char** argv);

}  // namespace lvsim
