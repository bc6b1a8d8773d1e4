#include "lvsim/cli/cmd_linearize.hpp"

#include <iostream>
#include <memory>

#include "lvsim/cli/cmd_trim.hpp"
#include "lvsim/cli/run_report.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/linear_output.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

struct LinearizeArgs {
  std::string case_file, output;
  std::vector<double> times;
  double every = 0, omega_min = 0.01, omega_max = 100;
  int points = 50;
};

void checkGrid(const LinearizeArgs& a) {
  if (!(a.omega_min > 0))
    throw InputError(a.case_file, "--omega-min", 0, "must be > 0 (got " + formatNumber(a.omega_min, 10) + ")");
  if (!(a.omega_max > a.omega_min))
    throw InputError(a.case_file, "--omega-max", 0,
                     "the frequency grid is empty: omega-max " + formatNumber(a.omega_max, 10) + " <= omega-min " +
                         formatNumber(a.omega_min, 10));
  if (a.points < 2) throw InputError(a.case_file, "--points", 0, "need >= 2 points per decade (got " + std::to_string(a.points) + ")");
}

int runLinearize(const LinearizeArgs& a, int argc, char** argv) {
  double t_now = 0;
  try {
    checkGrid(a);
    const RunCase c = readRunCase(a.case_file);
    RunSetup s = buildRun(c);
    printWarnings(std::cerr, "linearize", s);
    if (s.model->layout().actuator < 0)
      throw InputError(a.case_file, "control.actuator", 0, "linearize breaks the loop at beta_c, the actuator's input: it needs control.actuator = true");
    std::vector<double> nodes;
    for (const Section2& sc : s.data.coefficients) nodes.push_back(sc.t);
    LinearTable table;
    table.groups = modeGroups(*s.model);
    table.state_names = s.model->stateNames(), table.state_units = s.model->stateUnits();
    table.omega_min = a.omega_min, table.omega_max = a.omega_max, table.points_per_decade = a.points;
    std::vector<FrozenLinearization> frozen;
    std::vector<double> modal;
    for (double t : frozenTimes(a.case_file, nodes, a.times, a.every)) {
      t_now = t;
      frozen.push_back(linearizeAt(*s.model, t, table.spec, table.groups));
      for (double w : modalFrequencies(frozen.back())) modal.push_back(w);
    }
    table.omega = frequencyGrid(a.omega_min, a.omega_max, a.points, modal);  // one grid: dense near every time's modes
    for (FrozenLinearization& f : frozen) {
      t_now = f.trim.t;
      table.points.push_back(respondOnGrid(std::move(f), table.omega, table.groups));
    }
    writeLinearH5(a.output, table, runCaseAttributes(c), makeProvenance(argc, argv, s.input_files));
    std::cout << "lvsim linearize: " << table.points.size() << " times, " << table.omega.size() << " frequencies -> "
              << a.output << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "lvsim linearize: " << e.what() << "\n";
    return 2;
  } catch (const TrimError& e) {  // the linearization point is the drift trim (docs/linear-analysis.md)
    std::cerr << "lvsim linearize: " << a.case_file << ": trim at t = " << formatNumber(t_now, 10) << " s: " << e.what() << "\n";
    return e.reason() == "kinsol" ? 3 : 2;
  } catch (const std::exception& e) {  // e.g. a pole of the open loop on the grid
    std::cerr << "lvsim linearize: " << a.case_file << ": t = " << formatNumber(t_now, 10) << " s: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void addLinearizeCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<LinearizeArgs>();
  CLI::App* sub = app.add_subcommand("linearize", "Frozen-time linear analysis: modes, L(jw) at beta_c, stability margins");
  sub->add_option("case", args->case_file, "case file (TOML)")->required();
  sub->add_option("-o,--output", args->output, "HDF5 linearization file")->required();
  auto* times = sub->add_option("--times", args->times, "frozen times (s), comma-separated")->delimiter(',');
  sub->add_option("--every", args->every, "frozen times every DT seconds from the first node")
      ->check(CLI::PositiveNumber)
      ->excludes(times);
  sub->add_option("--omega-min", args->omega_min, "lowest frequency of the grid (rad/s)")->capture_default_str();
  sub->add_option("--omega-max", args->omega_max, "highest frequency of the grid (rad/s)")->capture_default_str();
  sub->add_option("--points", args->points, "log-grid points per decade (plus 41 near each lightly damped pole)")->capture_default_str();
  sub->callback([args, argc, argv]() {
    const int rc = runLinearize(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
