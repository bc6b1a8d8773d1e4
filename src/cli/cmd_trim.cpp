#include "lvsim/cli/cmd_trim.hpp"

#include <cmath>
#include <iostream>
#include <memory>

#include "lvsim/cli/run_report.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/trim_output.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

struct TrimArgs {
  std::string case_file, output, kind = "drift";
  std::vector<double> times;
  double every = 0, drift = 0, drift_rate = 0;
};

int runTrim(const TrimArgs& a, int argc, char** argv) {
  std::string key = "--kind " + a.kind;
  try {
    const RunCase c = readRunCase(a.case_file);
    RunSetup s = buildRun(c);
    printWarnings(std::cerr, "trim", s);
    std::vector<double> nodes;
    for (const Section2& sc : s.data.coefficients) nodes.push_back(sc.t);
    const std::vector<double> times = frozenTimes(a.case_file, nodes, a.times, a.every);
    TrimTable table;
    table.output_names = s.model->outputNames(), table.output_units = s.model->outputUnits();
    table.spec.kind = a.kind == "full" ? TrimKind::Full : TrimKind::Drift;
    table.spec.drift = a.drift, table.spec.drift_rate = a.drift_rate;
    for (double t : times) table.points.push_back(trimAt(*s.model, t, table.spec));
    std::map<std::string, std::string> config = runCaseAttributes(c);
    config["trim.kind"] = a.kind;
    writeTrimH5(a.output, table, config, makeProvenance(argc, argv, s.input_files));
    long iters = 0;
    for (const TrimResult& p : table.points) iters += p.kinsol.iterations;
    std::cout << "lvsim trim: " << a.kind << ", " << times.size() << " times, " << iters << " Newton iterations -> "
              << a.output << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "lvsim trim: " << e.what() << "\n";
    return 2;
  } catch (const TrimError& e) {  // no trim exists (singular, no consistent mode): the input's; KINSOL's failure: 3
    std::cerr << "lvsim trim: " << a.case_file << ": " << key << ": " << e.what() << "\n";
    return e.reason() == "kinsol" ? 3 : 2;
  } catch (const std::exception& e) {
    std::cerr << "lvsim trim: " << a.case_file << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

std::vector<double> frozenTimes(const std::string& case_file, const std::vector<double>& nodes,
                                const std::vector<double>& times, double every) {
  const double lo = nodes.front(), hi = nodes.back();
  const std::string span = "[" + formatNumber(lo, 10) + ", " + formatNumber(hi, 10) + "] s";
  if (every > 0) {
    std::vector<double> grid;
    for (long k = 0; lo + k * every <= hi * (1 + 1e-12); ++k) grid.push_back(std::min(lo + k * every, hi));
    return grid;
  }
  if (times.empty()) return nodes;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!(times[i] >= lo && times[i] <= hi))
      throw InputError(case_file, "--times", 0,
                       "t = " + formatNumber(times[i], 10) + " s is outside the vehicle's span " + span);
    if (i > 0 && !(times[i] > times[i - 1]))
      throw InputError(case_file, "--times", 0, "times must increase (t = " + formatNumber(times[i], 10) + " s)");
  }
  return times;
}

void addTrimCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<TrimArgs>();
  CLI::App* sub = app.add_subcommand("trim", "Trim of the frozen closed loop at flight times (KINSOL)");
  sub->add_option("case", args->case_file, "case file (TOML)")->required();
  sub->add_option("-o,--output", args->output, "HDF5 trim file")->required();
  auto* times = sub->add_option("--times", args->times, "frozen times (s), comma-separated")->delimiter(',');
  sub->add_option("--every", args->every, "frozen times every DT seconds from the first node")
      ->check(CLI::PositiveNumber)
      ->excludes(times);
  sub->add_option("--kind", args->kind, "full equilibrium or quasi-steady with given drift")
      ->check(CLI::IsMember({"full", "drift"}));
  sub->add_option("--drift", args->drift, "drift Y (m), --kind drift");
  sub->add_option("--drift-rate", args->drift_rate, "drift rate Y' (m/s), --kind drift");
  sub->callback([args, argc, argv]() {
    const int rc = runTrim(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
