#include "lvsim/cli/cmd_run.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "lvsim/cli/run_report.hpp"
#include "lvsim/cli/verbosity.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/run_setup.hpp"
#include "lvsim/sim/simulate.hpp"
#include "lvsim/sim/trim.hpp"

namespace lvsim {

namespace {

struct RunArgs {
  std::string case_file, output, solver, init = "case", coefficients;
  std::string method, table, dt, rtol, breakpoints;  // [solver] overrides, as text for the case's field list
  bool list_states = false;
  int threads = 0;  // of a Data Program computed in memory; 0: the machine's cores
  CLI::Option *dt_opt = nullptr, *rtol_opt = nullptr, *method_opt = nullptr, *table_opt = nullptr,
              *breakpoints_opt = nullptr;
};

// --method: the case's BDF-only or order settings must still hold for the new method.
void checkMethod(const CvodeOptions& o) {
  if (o.stald && o.method != CvodeMethod::bdf)
    throw InputError("", "--method", 0, "adams, but the case sets solver.stald = true (BDF only)");
  if (o.method == CvodeMethod::bdf && o.max_order > 5)
    throw InputError("", "--method", 0, "bdf, but the case sets solver.max_order = " + std::to_string(o.max_order) + " (BDF: 1..5)");
}

// Command-line overrides of the case file (recorded in the output's command_line and /config). Each
// is the [solver] key of its name, read through the case's field list: one that the chosen
// integrator does not read, a NaN or an out-of-range value is an error, not silently dropped.
// Returns the warnings (--solver leaving the case's own integrator options unused).
std::vector<std::string> applyOverrides(const RunArgs& a, RunCase& c) {
  std::vector<std::string> warnings;
  if (!a.solver.empty()) warnings = overrideSolverKind(c, a.solver, "--solver");
  const std::pair<const CLI::Option*, const std::string*> overrides[] = {
      {a.method_opt, &a.method}, {a.table_opt, &a.table}, {a.dt_opt, &a.dt}, {a.rtol_opt, &a.rtol},
      {a.breakpoints_opt, &a.breakpoints}};
  for (const auto& [opt, value] : overrides)
    if (opt->count()) overrideSolverKey(c, opt->get_name().substr(2), *value, opt->get_name());
  if (a.method_opt->count()) checkMethod(c.cvode);
  if (a.table_opt->count() && !findArkodeTable(c.arkode.table))
    throw InputError("", "--table", 0, "unknown ARKODE table '" + a.table + "'");
  if (c.solver == SolverKind::Rkg && !(c.rkg.dt > 0))
    throw InputError(c.file, "solver.dt", 0, "the RKG path needs a step: solver.dt or --dt");
  c.options.accel = accelMethodOf(c);  // /config records the method the overridden run uses
  checkRunLimits(c);                   // --dt may raise the step count past the limit
  return warnings;
}

int runCase(const RunArgs& a, int argc, char** argv) {
  try {
    if (a.output.empty() && !a.list_states) throw InputError("", "--output", 0, "required (the HDF5 run file)");
    RunCase c = readRunCase(a.case_file);
    const std::vector<std::string> warnings = applyOverrides(a, c);
    if (!a.coefficients.empty()) c.coefficient_file = a.coefficients;
    RunSetup s = buildRun(c, runCaseDataProgram(c, a.threads, true));
    s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
    printWarnings(std::cerr, "run", s);
    if (a.list_states) {
      printStateList(std::cout, *s.model);
      return kExitOk;
    }
    warnPlaceholders(std::cerr, s);
    if (a.init != "case") s.y0 = trimInitialState(*s.model, c.t0, a.init);  // docs/trim.md
    RunOutcome run;
    {
      ProgressObserver progress(c.t_final);
      run = simulate(s, c, &progress);
    }
    const RunStatusInfo& st = run.status;
    writeRunFile(a.output, s, run, makeProvenance(argc, argv, s.input_files));
    if (!st.ok) {
      std::cerr << "lvsim run: " << a.case_file << ": solver failed: " << st.message << " (partial results in "
                << a.output << ")\n";
      return kExitSolver;
    }
    if (verbosity() != Verbosity::quiet)
      std::cout << "lvsim run: " << st.integrator << ", " << run.record.t.size() << " samples, "
                << run.record.events.size() << " events, " << run.solution.stats.total.at("steps") << " steps -> "
                << a.output << "\n";
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << "lvsim run: " << e.what() << "\n";
    return kExitInput;
  } catch (const OutputError& e) {
    std::cerr << "lvsim run: " << e.what() << "\n";
    return kExitIo;
  } catch (const TrimError& e) {  // --init trim: no trim exists (the input's, 2) or KINSOL failed (3), as lvsim trim
    std::cerr << "lvsim run: " << a.case_file << ": --init " << a.init << ": " << e.what() << "\n";
    return e.reason() == "kinsol" ? kExitSolver : kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "lvsim run: " << a.case_file << ": " << e.what() << "\n";
    return exitCodeOf(e);
  }
}

}  // namespace

void addRunCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "Simulation: the closed-loop vehicle through a case, CVODE, ARKODE or RKG");
  sub->add_option("case", args->case_file, "case file (TOML)")->required();  // the reader reports a missing file in one line
  sub->add_option("-o,--output", args->output, "HDF5 run file (required unless --list-states)");
  sub->add_flag("--list-states", args->list_states, "list the states and outputs of the case's model (name, units) and exit");
  sub->add_option("--solver", args->solver, "override the case's solver: cvode, arkode or rkg");
  args->method_opt = sub->add_option("--method", args->method, "override the CVODE method")
                         ->check(CLI::IsMember({"bdf", "adams"}));
  args->table_opt = sub->add_option("--table", args->table, "override the ARKODE table (docs/case-format.md)");
  args->dt_opt = sub->add_option("--dt", args->dt, "RKG step (s)")->type_name("FLOAT");
  args->rtol_opt = sub->add_option("--rtol", args->rtol, "CVODE / ARKODE relative tolerance")->type_name("FLOAT");
  args->breakpoints_opt = sub->add_option("--breakpoints", args->breakpoints, "CVODE / ARKODE breakpoint policy")
                              ->check(CLI::IsMember({"ignore", "stop", "reinit"}));
  sub->add_option("--coefficients", args->coefficients, "coefficient file of lvsim data (replaces the case's coefficient_file)");
  sub->add_option("-j,--threads", args->threads, "threads of a Data Program computed in memory (default: all cores)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--init", args->init, "initial state: the case's [initial], the full trim or the drift trim at t0")
      ->check(CLI::IsMember({"case", "trim", "trim-drift"}));
  sub->callback([args, argc, argv]() {
    const int rc = runCase(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
