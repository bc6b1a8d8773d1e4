#pragma once
#include <CLI/CLI.hpp>

namespace lvsim {

// `lvsim case-keys [TABLE]`: the case file's key tables as markdown, generated from the field lists
// (io/case_schema.hpp caseKeyTables): every table between its docs marker lines (what
// docs/case-format.md holds; scripts/update_case_docs.py writes them there), or the one named
// (top, control, ..., solver.cvode, output). An unknown name: exit 2, listing the names.
void addCaseKeysCommand(CLI::App& app);

}  // namespace lvsim
