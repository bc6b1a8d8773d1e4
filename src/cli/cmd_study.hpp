#pragma once
#include <CLI/CLI.hpp>

namespace lvsim {

// `lvsim study KIND STUDY.toml -o DIR [-j N] [--no-report]` (docs/study-format.md): the runs of the
// study in parallel, resumable; DIR/study.h5, DIR/report.md and PNG figures. Exit 0; 2 on bad input
// (also: a reference that fails its agreement check, a DIR that is a file); 1 on other errors.
void addStudyCommand(CLI::App& app, int argc, char** argv);

}  // namespace lvsim
