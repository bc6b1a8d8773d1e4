#include "cli/cmd_run.hpp"

#include <iostream>
#include <memory>

#include "cli/provenance.hpp"
#include "cli/run_setup.hpp"
#include "io/errors.hpp"
#include "io/run_output.hpp"

namespace lvsim {

namespace {

struct RunArgs {
  std::string case_file, output, solver, method, breakpoints, coefficients;
  double dt = 0, rtol = 0;
  int threads = 0;  // Data Program in memory: <= 0 = the machine's cores
};

// Command-line overrides of the case file (recorded in the output's command_line and /config).
void applyOverrides(const RunArgs& a, RunCase& c) {
  if (a.solver == "cvode") c.solver = SolverKind::Cvode;
  if (a.solver == "rkg") c.solver = SolverKind::Rkg;
  if (a.method == "bdf") c.cvode.method = CvodeMethod::bdf;
  if (a.method == "adams") c.cvode.method = CvodeMethod::adams;
  if (c.cvode.method == CvodeMethod::adams) c.cvode.stald = false;  // STALD is a BDF option
  if (!a.coefficients.empty()) c.coefficients = a.coefficients;
  if (a.dt > 0) c.rkg.dt = a.dt;
  if (a.rtol > 0) c.cvode.rtol = a.rtol;
  if (a.breakpoints == "ignore") c.cvode.breakpoints = BreakpointPolicy::ignore;
  if (a.breakpoints == "stop") c.cvode.breakpoints = BreakpointPolicy::stop;
  if (a.breakpoints == "reinit") c.cvode.breakpoints = BreakpointPolicy::reinit;
  if (c.solver == SolverKind::Rkg && !(c.rkg.dt > 0))
    throw InputError(c.file, "solver.dt", 0, "the RKG path needs a step: solver.dt or --dt");
}

RunRecorder makeRecorder(ClosedLoopVehicle& model, double eigen_dt) {
  RunNames names{model.stateNames(), model.stateUnits(), model.outputNames(), model.outputUnits()};
  // The model is evaluated in the sample's mode, then put back (the integrator owns the mode).
  auto eval = [&model](double t, const Eigen::VectorXd& y, int mode, Eigen::VectorXd& ydot, Eigen::VectorXd& out) {
    const int keep = model.mode();
    model.setMode(mode);
    ydot.resize(model.size());
    model.rhs(t, y.data(), ydot.data());
    out = model.outputs(t, y.data()).values();
    model.setMode(keep);
  };
  auto eigen = [&model](double t, const Eigen::VectorXd& y, int mode) {
    const int keep = model.mode();
    model.setMode(mode);
    Eigen::VectorXcd lambda = model.linearize(t, y.data()).eigenvalues;
    model.setMode(keep);
    return lambda;
  };
  return RunRecorder(names, eval, eigen, eigen_dt);
}

std::string integratorName(const RunCase& c) {
  if (c.solver == SolverKind::Rkg) return "rkg";
  return c.cvode.method == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams";
}

RunStatusInfo runCvode(RunSetup& s, RunRecorder& rec, SolverStats& stats) {
  const RunCase& c = s.run_case;
  DriverOptions d = c.driver;
  d.t0 = c.t0, d.t_final = c.t_final;
  const HybridResult r = runHybridCvode(*s.model, s.y0, c.cvode, d, &rec);
  stats = r.stats;
  RunStatusInfo st;
  st.ok = r.status == RunStatus::ok;
  st.message = r.message;
  if (r.failure) {
    st.failure_flag = r.failure->flag();
    st.failure_time = r.failure->t();
    for (const WeightedError& w : r.failure->worst()) st.worst.emplace_back(w.name, w.value);
  }
  return st;
}

RunStatusInfo runFixedStep(RunSetup& s, RunRecorder& rec, SolverStats& stats) {
  const RunCase& c = s.run_case;
  RkgOptions o = c.rkg;
  o.t_end = c.t_final;
  if (c.driver.dt_out > 0) o.output_dt = c.driver.dt_out;
  Eigen::VectorXd y = s.y0;
  RunStatusInfo st;
  try {
    stats.addSegment(runRkg(*s.model, c.t0, y, o, rec.rkgSampleFn(), rec.rkgEventFn()));
  } catch (const std::exception& e) {  // chattering or a non-finite state: keep what was computed
    st.ok = false;
    st.message = e.what();
    st.failure_flag = "rkg_failure";
    st.failure_time = rec.record().t.empty() ? c.t0 : rec.record().t.back();
  }
  return st;
}

int runCase(const RunArgs& a, int argc, char** argv) {
  try {
    RunCase c = readRunCase(a.case_file);
    applyOverrides(a, c);
    RunSetup s = buildRun(c, a.threads);
    RunRecorder rec = makeRecorder(*s.model, c.eigen_dt);
    SolverStats stats;
    RunStatusInfo st = c.solver == SolverKind::Cvode ? runCvode(s, rec, stats) : runFixedStep(s, rec, stats);
    st.integrator = integratorName(c);
    st.variant = c.variant == Variant::Resolved ? "resolved" : "1967-literal";
    st.impact_law = c.stop.impact == ImpactLaw::Seed ? "seed" : "momentum";
    st.stop_rule = c.solver == SolverKind::Rkg ? toString(c.rkg.rule) : "event";
    ProvenanceAttrs prov = makeProvenance(argc, argv, s.input_files);
    prov["coefficient_file"] = s.coefficient_file;  // "" = the Data Program ran in memory
    prov["coefficient_content_hash"] = s.coefficient_hash;
    writeRunH5(a.output, rec.record(), stats, st, runCaseAttributes(c), prov);
    if (!st.ok) {
      std::cerr << "lvsim run: " << a.case_file << ": solver failed: " << st.message << " (partial results in "
                << a.output << ")\n";
      return 3;
    }
    std::cout << "lvsim run: " << st.integrator << ", " << rec.record().t.size() << " samples, "
              << rec.record().events.size() << " events, " << stats.total["steps"] << " steps -> " << a.output << "\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "lvsim run: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lvsim run: " << a.case_file << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void addRunCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "Simulation: the closed-loop vehicle through a case, CVODE or RKG");
  sub->add_option("case", args->case_file, "case file (TOML)")->required();  // the reader reports a missing file in one line
  sub->add_option("-o,--output", args->output, "HDF5 run file")->required();
  sub->add_option("--solver", args->solver, "override the case's solver")->check(CLI::IsMember({"cvode", "rkg"}));
  sub->add_option("--method", args->method, "override the CVODE method")->check(CLI::IsMember({"bdf", "adams"}));
  sub->add_option("--dt", args->dt, "RKG step (s)")->check(CLI::PositiveNumber);
  sub->add_option("--rtol", args->rtol, "CVODE relative tolerance")->check(CLI::PositiveNumber);
  sub->add_option("--coefficients", args->coefficients, "coefficient file of lvsim data (overrides the case's)");
  sub->add_option("-j,--threads", args->threads, "threads of a Data Program computed in memory (default: all cores)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--breakpoints", args->breakpoints, "CVODE breakpoint policy")
      ->check(CLI::IsMember({"ignore", "stop", "reinit"}));
  sub->callback([args, argc, argv]() {
    const int rc = runCase(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
