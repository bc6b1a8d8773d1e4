#include "lvsim/cli/app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "lvsim/cli/cmd_case_keys.hpp"
#include "lvsim/cli/cmd_compare.hpp"
#include "lvsim/cli/cmd_data.hpp"
#include "lvsim/cli/cmd_linearize.hpp"
#include "lvsim/cli/cmd_run.hpp"
#include "lvsim/cli/cmd_trim.hpp"
#include "lvsim/cli/cmd_study.hpp"
#include "lvsim/cli/cmd_wind.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_file.hpp"
#include "lvsim/cli/verbosity.hpp"
#include "lvsim/version.hpp"

namespace lvsim {

int runCli(int argc, char** argv) {
  installTempFileCleanup();  // SIGINT/SIGTERM/SIGXFSZ during a write leave no temporary file
  CLI::App app{"lvsim: pitch-plane simulation of a flexible, sloshing launch vehicle (LVSP/LVDP 1967)"};
  app.set_version_flag("--version", std::string("lvsim ") + kVersion + " (git " + kGitCommit + ")");
  app.require_subcommand(1);
  addDataCommand(app, argc, argv);
  addRunCommand(app, argc, argv);
  addCompareCommand(app, argc, argv);
  addWindCommand(app, argc, argv);
  addTrimCommand(app, argc, argv);
  addStudyCommand(app, argc, argv);
  addLinearizeCommand(app, argc, argv);
  addCaseKeysCommand(app);
  addVerbosityFlags(app);  // -q / -v on every subcommand above
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // the subcommand has printed its one-line error
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Usage errors (CLI11's codes 105-109 and others): one line, exit code 2 (errors.hpp).
    std::cerr << formatInputError("lvsim", "", 0, std::string(e.what()) + " (see lvsim --help)") << "\n";
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace lvsim
