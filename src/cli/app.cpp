#include "cli/app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/cmd_compare.hpp"
#include "cli/cmd_data.hpp"
#include "cli/cmd_linearize.hpp"
#include "cli/cmd_run.hpp"
#include "cli/cmd_trim.hpp"
#include "cli/cmd_wind.hpp"
#include "lvsim/version.hpp"

namespace lvsim {

int runCli(int argc, char** argv) {
  CLI::App app{"lvsim: pitch-plane simulation of a flexible, sloshing launch vehicle (LVSP/LVDP 1967)"};
  app.set_version_flag("--version", std::string("lvsim ") + kVersion + " (git " + kGitCommit + ")");
  app.require_subcommand(1);
  addDataCommand(app, argc, argv);
  addRunCommand(app, argc, argv);
  addCompareCommand(app, argc, argv);
  addWindCommand(app, argc, argv);
  addTrimCommand(app, argc, argv);
  addLinearizeCommand(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // the subcommand has printed its one-line error
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}

}  // namespace lvsim
