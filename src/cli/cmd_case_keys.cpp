#include "lvsim/cli/cmd_case_keys.hpp"

#include <iostream>
#include <memory>
#include <string>

#include "lvsim/io/case_schema.hpp"
#include "lvsim/io/errors.hpp"

namespace lvsim {

namespace {

int printKeyTables(const std::string& only) {
  std::string names;
  for (const KeyTable& t : caseKeyTables()) {
    names += (names.empty() ? "" : ", ") + t.id;
    if (only.empty()) std::cout << keyTableBegin(t.id) << "\n" << t.markdown << kKeyTableEnd << "\n\n";
    if (only == t.id) {
      std::cout << t.markdown;
      return kExitOk;
    }
  }
  if (only.empty()) return kExitOk;
  std::cerr << formatInputError("lvsim case-keys", only, 0, "no such table (" + names + ")") << "\n";
  return kExitInput;
}

}  // namespace

void addCaseKeysCommand(CLI::App& app) {
  auto table = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("case-keys", "The case file's key tables (markdown), from the field lists");
  sub->add_option("table", *table, "one table: top, control, control.filters, ..., solver.cvode, output");
  sub->callback([table]() {
    const int rc = printKeyTables(*table);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
