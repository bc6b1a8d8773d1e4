#include "lvsim/io/run_case.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lvsim/io/case_schema.hpp"
#include "lvsim/io/coefficient_file.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/input_limits.hpp"
#include "lvsim/io/number.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/format.hpp"
#include "lvsim/sim/case_fields.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;

// The acceleration method follows from the solver choice (recorded in /config, never read).
const Names<AccelMethod> kAccel{
    {"lu", AccelMethod::LU}, {"cascade-exact", AccelMethod::CascadeExact}, {"cascade-tables", AccelMethod::CascadeTables}};

std::string text(double v) { return fieldText(v); }

// The file named by `key` must be a regular file. The non-throwing query: a name the system
// rejects (too long, found by fuzzing) is this one-line error, not a filesystem_error.
void requireNamedFile(const TomlSection& s, const std::string& key, const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    s.fail(key, "file not found: " + file.string() + (ec ? " (" + ec.message() + ")" : ""));
}

// The sub-table `key` of s, or an empty table when absent (all its defaults apply).
TomlSection optionalSection(const TomlSection& s, const std::string& key) {
  static const toml::table empty;
  return s.has(key) ? s.section(key) : TomlSection(empty, s.file(), s.keyPath(key));
}

// ---------------- [control] ----------------

// The constants each filter of B.37-B.46 uses (filters.hpp factories).
std::vector<std::string> neededConstants(ControlOption option, NotchOption notch) {
  std::vector<std::string> k;
  auto q = [&](int i) { k.push_back("zeta" + std::to_string(i)), k.push_back("omega" + std::to_string(i)); };
  if (option == ControlOption::One) {
    for (int i : {1, 2, 3}) q(i);
    if (notch != NotchOption::A) q(4);
    if (notch == NotchOption::B) k.push_back("omega5");
    if (notch == NotchOption::C) q(5);
    k.insert(k.end(), {"omega_r1", "omega_r2"});
  } else {
    for (int i : {1, 3, 4, 5, 6, 7, 8}) q(i);
    k.insert(k.end(), {"omega2", "omega9"});
  }
  k.push_back("omega_a");
  return k;
}

FilterConstants readFilters(const TomlSection& f, ControlOption option, NotchOption notch) {
  FilterConstants c;
  const FieldReader r(f);
  visitFilterFields(r, c);
  const std::string filters = option == ControlOption::One ? "F_N, F_rg, F_a" : "F_pg, F_rg, F_a";
  for (const std::string& k : neededConstants(option, notch))
    if (!f.has(k)) f.fail(k, "missing key (needed by " + filters + " of Option " +
                                 std::to_string(static_cast<int>(option)) + ")");
  f.finish();
  return c;
}

// Step gains (one switch_times list for a0, a1 and a switching K_N) mapped by stepSchedule.
GainScheduleParams stepParams(const StepGains& g) {
  const StepGain a0{g.switch_times, g.a0}, a1{g.switch_times, g.a1};
  const StepGain K_N = g.K_N_steps.empty() ? StepGain{{}, {g.K_N}} : StepGain{g.switch_times, g.K_N_steps};
  GainScheduleParams p = stepSchedule(a0, a1, K_N);
  p.g_3 = g.g3;
  p.g_4 = g.g4;
  p.a_2 = g.a2;
  p.a2_equals_a0 = g.a2_equals_a0;
  return p;
}

GainSchedule readGains(const TomlSection& control) {
  const TomlSection g = control.section("gains");
  const FieldReader r(g);
  GainForm form = GainForm::steps;
  visitGainFormField(r, form);
  try {
    GainScheduleParams p;
    if (form == GainForm::steps) {
      StepGains steps;
      visitStepGainFields(r, steps);
      p = stepParams(steps);
    } else {
      visitB4Fields(r, p);
    }
    GainSchedule s(p);
    g.finish();
    return s;
  } catch (const std::invalid_argument& e) {
    // "gain schedule: NAME ...": locate the error at NAME's line when the file has that key.
    std::string what = e.what();
    const std::string prefix = "gain schedule: ";
    if (what.compare(0, prefix.size(), prefix) == 0) what = what.substr(prefix.size());
    const std::string name = what.substr(0, what.find_first_of(" :"));
    if (g.has(name)) g.fail(name, what.compare(0, name.size() + 2, name + ": ") ? what : what.substr(name.size() + 2));
    control.fail("gains", what);
  }
}

ControlConfig readControl(const TomlSection& s) {
  ControlConfig c;
  const FieldReader r(s);
  visitControlFields(r, c);
  if (c.option == ControlOption::Two && s.has("notch")) s.fail("notch", "F_N exists in Option 1 only");
  if (c.option == ControlOption::One && s.has("option2_printed_form"))
    s.fail("option2_printed_form", "applies to Option 2 only");
  if (c.option2_printed_form && !c.actuator)
    s.fail("actuator", "the printed Option 2 form (g4 Y'') without the actuator is an algebraic loop");
  c.filters = readFilters(s.section("filters"), c.option, c.notch);
  try {  // the factories' range checks (omega > 0, zeta >= 0)
    c.option == ControlOption::One ? makeF_N(c.notch, c.filters) : makeF_pg(c.filters);
    c.option == ControlOption::One ? makeF_rg1(c.filters) : makeF_rg2(c.filters);
    makeF_a(c.filters);
  } catch (const std::invalid_argument& e) {
    s.fail("filters", e.what());
  }
  c.gains = readGains(s);
  s.finish();
  return c;
}

// ---------------- [stop], [aero] ----------------

StopConfig readStop(const TomlSection& s, const RunCase& rc) {
  StopConfig c = rc.stop;  // the rule, set with the solver's (setStopRule)
  const FieldReader r(s);
  visitStopFields(r, c);
  if (!(c.beta_max > 0 && c.beta_max < M_PI / 2)) s.fail("beta_max", "must lie in (0, 90) deg");
  const bool clampRun = rc.solver == SolverKind::Rkg && c.rule == StopRule::clamp1967;
  bool clamp = clampRun;
  visitStopRuleField(r, clamp);
  if (clamp && !clampRun)
    s.fail("rule", "\"1967-clamp\" is an RKG study mode: needs solver.kind = \"rkg\" and solver.rule = \"1967-clamp\"");
  if (!clamp && clampRun)
    s.fail("rule", "\"event\" contradicts solver.rule = \"1967-clamp\" (use \"1967-clamp\" or omit the key)");
  s.finish();
  return c;
}

// Aero CSV: columns t [s], alpha_deg [deg], C_N [1], x_cp [m]; one row per grid point, rows ordered
// by t, and within each t by alpha, every t with the same alpha list.
AeroTable2D readAeroCsv(const std::string& csv) {  // readCsvColumn: checked numbers, equal row lengths
  const std::vector<double> t = readCsvColumn(csv, "t"), a = readCsvColumn(csv, "alpha_deg"),
                            cn = readCsvColumn(csv, "C_N"), xcp = readCsvColumn(csv, "x_cp");
  std::vector<double> times, alphas;
  for (std::size_t r = 0; r < t.size() && t[r] == t[0]; ++r) alphas.push_back(a[r] * M_PI / 180.0);
  const std::size_t na = alphas.size();
  if (na == 0 || t.size() % na != 0)
    throw std::invalid_argument(csv + ": " + std::to_string(t.size()) + " rows do not form a grid of " +
                                std::to_string(na) + " angles per time");
  const auto nt = static_cast<Eigen::Index>(t.size() / na);
  Eigen::MatrixXd CN(nt, static_cast<Eigen::Index>(na)), XCP(nt, static_cast<Eigen::Index>(na));
  for (std::size_t r = 0; r < t.size(); ++r) {
    const std::size_t i = r / na, j = r % na;
    if (j == 0) times.push_back(t[r]);
    if (t[r] != times[i] || a[r] * M_PI / 180.0 != alphas[j])
      throw std::invalid_argument(csv + ": data row " + std::to_string(r + 1) + " (t = " + text(t[r]) +
                                  ", alpha_deg = " + text(a[r]) +
                                  ") breaks the grid (rows by t, then the first time's alpha list)");
    CN(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = cn[r];
    XCP(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = xcp[r];
  }
  return AeroTable2D(times, alphas, CN, XCP);
}

void readAero(const TomlSection& s, RunCase& rc) {
  const FieldReader r(s);
  visitAeroSection(r, rc);
  const AeroConfig& c = rc.aero;
  if (!rc.aero_table.empty()) {
    requireNamedFile(s, "table", rc.aero_table);
    try {
      rc.aero.table = readAeroCsv(rc.aero_table);
    } catch (const std::exception& e) {  // InputError from the CSV reader or AeroTable2D's checks
      s.fail("table", e.what());
    }
  } else if (c.nonlinear) {
    s.fail("table", "missing key (nonlinear = true needs the C_N/x_cp table)");
  }
  if (!(c.alpha_down > 0 && c.alpha_down < c.alpha_up))
    s.fail(s.has("alpha_down") ? "alpha_down" : "alpha_up", "need 0 < alpha_down < alpha_up (hysteresis)");
  s.finish();
}

// ---------------- [solver], [output] ----------------

// The integrators by their field lists: who reads a [solver] key, for the messages when another
// integrator is chosen.
struct Reader {
  SolverKind kind;
  const char* name;
  const char* article;
};
const Reader kReaders[] = {{SolverKind::Cvode, "CVODE", "a"}, {SolverKind::Arkode, "ARKODE", "an"}, {SolverKind::Rkg, "RKG", "an"}};

const std::set<std::string>& integratorKeys(SolverKind kind) {
  static const std::map<SolverKind, std::set<std::string>> keys = [] {
    std::map<SolverKind, std::set<std::string>> m;
    for (const Reader& r : kReaders) {
      KeyCollector k;
      SimCase c;
      visitIntegratorFields(k, c, r.kind);
      m[r.kind] = k.keys;
    }
    return m;
  }();
  return keys.at(kind);
}

std::vector<const Reader*> readersOf(const std::string& key) {
  std::vector<const Reader*> v;
  for (const Reader& r : kReaders)
    if (integratorKeys(r.kind).count(key)) v.push_back(&r);
  return v;
}

// "a CVODE option (and an ARKODE one)"
std::string ownerText(const std::vector<const Reader*>& readers) {
  std::string s = std::string(readers[0]->article) + " " + readers[0]->name + " option";
  for (std::size_t i = 1; i < readers.size(); ++i) s += std::string(" (and ") + readers[i]->article + " " + readers[i]->name + " one)";
  return s;
}

// A key of another integrator is an error, not silently unused.
void rejectForeignKeys(const TomlSection& s, SolverKind kind) {
  for (const Reader& other : kReaders)
    for (const std::string& k : integratorKeys(other.kind))
      if (s.has(k) && !integratorKeys(kind).count(k))
        s.fail(k, "is " + ownerText(readersOf(k)) + ", but solver.kind = \"" + nameOf(solverKindNames(), kind) + "\"");
}

// The rules between the keys of one integrator (the field list checks each key alone).
template <class Options>
void checkStepBounds(const TomlSection& s, const Options& o) {
  if (o.hmax > 0 && o.hmin > o.hmax) s.fail("hmin", "exceeds hmax");
}

void checkCvode(const TomlSection& s, const CvodeOptions& o) {
  checkStepBounds(s, o);
  const long qmax = o.method == CvodeMethod::bdf ? 5 : 12;
  if (o.max_order > qmax) s.fail("max_order", "must be 0 (default) or 1.." + std::to_string(qmax) + " for this method");
  if (o.stald && o.method != CvodeMethod::bdf) s.fail("stald", "stability-limit detection applies to BDF only");
  if (o.nonlinear_solver == NonlinearSolverKind::fixed_point) {
    for (const char* k : {"linear_solver", "jacobian"})
      if (s.has(k)) s.fail(k, "is a Newton option, but nonlinear_solver = \"fixed_point\" (no linear solver, no Jacobian)");
  } else if (s.has("fixed_point_m")) {
    s.fail("fixed_point_m", "applies to nonlinear_solver = \"fixed_point\" only");
  }
  if (o.linear_solver == LinearSolverKind::klu && o.jacobian != JacobianKind::analytic)
    s.fail("linear_solver", "klu needs jacobian = \"analytic\" (CVODE has no sparse difference-quotient Jacobian)");
}

void checkArkode(const TomlSection& s, const ArkodeOptions& o) {
  const ArkodeTable* t = findArkodeTable(o.table);
  if (!t) s.fail("table", "unknown ARKODE table '" + o.table + "' (" + arkodeTableList() + ")");
  checkStepBounds(s, o);
  if (o.fixed_step == 0 && t->embedded_order == 0)
    s.fail("table", o.table + " has no embedded error estimate: it needs fixed_step > 0");
}

void readSolver(const TomlSection& s, RunCase& rc) {
  const FieldReader r(s);
  visitSolverKindField(r, rc);
  rejectForeignKeys(s, rc.solver);
  for (const std::string& k : integratorKeys(rc.solver))
    if (s.has(k)) rc.integrator_keys.push_back(k);
  visitIntegratorFields(r, rc, rc.solver);
  if (rc.solver == SolverKind::Cvode) checkCvode(s, rc.cvode);
  if (rc.solver == SolverKind::Arkode) checkArkode(s, rc.arkode);
  if (rc.solver == SolverKind::Rkg) setStopRule(rc, rc.rkg.rule);
  rc.options.accel = accelMethodOf(rc);
  visitSolverCommonFields(r, rc);
  s.finish();
}

void readOutput(const TomlSection& s, RunCase& rc) {
  DriverOptions& d = rc.driver;
  d.t0 = rc.t0;
  d.t_final = rc.t_final;
  const FieldReader fields(s);
  visitOutputFields(fields, rc);
  if (rc.solver == SolverKind::Rkg) {
    RkgOptions& r = rc.rkg;
    r.t_end = rc.t_final;
    r.guard = guardOf(d);
    r.output_dt = d.sample_steps ? 0.0 : d.dt_out;  // output_dt = 0: a sample every step
    const double m = std::round(r.output_dt / r.dt);
    if (r.output_dt > 0 && (m < 1 || std::abs(m * r.dt - r.output_dt) > 1e-9 * r.output_dt))
      s.fail("dt_out", "must be a multiple of solver.dt (" + text(r.dt) + " s) with the RKG solver");
  }
  s.finish();
}

// ---------------- top level ----------------

// [t0, t_final] (each key's own range is its field's; the vehicle's nodes are checked with the vehicle).
void checkTimes(const TomlSection& root, const RunCase& rc) {
  if (root.has("t_final") && !(rc.t_final > rc.t0)) root.fail("t_final", "must be > t0 = " + text(rc.t0) + " s");
}

InitialState readInitial(const toml::table& doc, const TomlSection& root) {
  InitialState st;
  if (!root.has("initial")) return st;
  const TomlSection s = root.section("initial");
  for (const auto& [k, n] : *doc.get("initial")->as_table()) st.values[std::string(k.str())] = s.number(std::string(k.str()));
  return st;
}

}  // namespace

RunCase readRunCase(const std::string& file) {
  const toml::table doc = parseTomlFile(file);
  const TomlSection root(doc, file, "");
  RunCase rc;
  rc.file = file;
  const FieldReader top(root);
  visitCaseTopFields(top, rc);
  requireNamedFile(root, "vehicle", rc.vehicle);
  if (!rc.coefficient_file.empty()) requireNamedFile(root, "coefficient_file", rc.coefficient_file);
  checkTimes(root, rc);
  readSolver(optionalSection(root, "solver"), rc);  // first: [stop] and [output] depend on it
  rc.control = readControl(root.section("control"));
  rc.stop = readStop(optionalSection(root, "stop"), rc);
  readAero(optionalSection(root, "aero"), rc);
  if (root.has("wind")) {
    const TomlSection wind = root.section("wind");  // marks the key, checks it is a table
    rc.wind = parseWindCase(*doc.get("wind")->as_table(), file);
    if (rc.wind.kind != "none") requireNamedFile(wind, "profile", rc.wind.profile_file);
  }
  rc.initial = readInitial(doc, root);
  readOutput(optionalSection(root, "output"), rc);
  root.finish();
  checkRunLimits(rc);
  return rc;
}

void requireSolverKey(const RunCase& c, const std::string& key, const std::string& option) {
  const std::vector<const Reader*> readers = readersOf(key);
  if (readers.empty() || integratorKeys(c.solver).count(key)) return;
  std::string names;
  for (const Reader* r : readers) names += (names.empty() ? "" : " and ") + std::string(r->name);
  throw InputError("", option, 0, "applies to " + names + " only, but the integrator is " + integratorName(c));
}

void overrideSolverKey(RunCase& c, const std::string& key, const std::string& value, const std::string& option) {
  requireSolverKey(c, key, option);
  FieldOverride o(key, value, option);
  visitIntegratorFields(o, c, c.solver);
  if (!o.found()) throw std::logic_error("overrideSolverKey: '" + key + "' is no overridable [solver] field");
  if (key == "rule") setStopRule(c, c.rkg.rule);
}

AccelMethod accelMethodOf(const RunCase& c) {
  if (c.solver == SolverKind::Cvode) return AccelMethod::LU;
  return c.rkg_coefficients == RkgCoefficients::Exact ? AccelMethod::CascadeExact : AccelMethod::CascadeTables;
}

void checkRunLimits(const RunCase& c) {
  const double span = c.t_final - c.t0;
  auto check = [&](double count, double limit, const std::string& key, const std::string& what) {
    if (!(count <= limit))
      throw InputError(c.file, key, 0, what + " gives " + formatNumber(count, 6) + " over " + formatNumber(span, 6) +
                                           " s (limit " + formatNumber(limit, 6) + ")");
  };
  if (c.solver == SolverKind::Rkg) {
    const double steps = span / c.rkg.dt;
    check(steps, kMaxRkgSteps, "solver.dt", "dt = " + formatNumber(c.rkg.dt, 6) + " s: " + "the step count");
    if (c.driver.sample_steps || !(c.driver.dt_out > 0))
      check(steps, kMaxOutputSamples, "output.sample_steps", "a sample every step");
  }
  if (c.driver.dt_out > 0)
    check(span / c.driver.dt_out, kMaxOutputSamples, "output.dt_out",
          "dt_out = " + formatNumber(c.driver.dt_out, 6) + " s: the sample count");
}

std::vector<std::string> overrideSolverKind(RunCase& c, const std::string& name, const std::string& option) {
  const SolverKind file_kind = c.solver;
  bool known = false;
  std::string list;
  for (const auto& [n, k] : solverKindNames()) {
    if (name == n) c.solver = k, known = true;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  if (!known) throw InputError("", option, 0, "unknown integrator '" + name + "' (" + list + ")");
  if (c.solver != SolverKind::Rkg && c.stop.rule == StopRule::clamp1967)  // the model would clamp nowhere
    throw InputError("", option, 0, name + ", but the case's solver.rule = \"1967-clamp\" is an RKG study mode");
  if (c.solver == file_kind || c.integrator_keys.empty()) return {};
  std::string keys;
  for (const std::string& k : c.integrator_keys) keys += (keys.empty() ? "solver." : ", solver.") + k;
  return {c.file + ": " + keys + ": " + nameOf(solverKindNames(), file_kind) + " options, not used by " + option + " " + name};
}

std::map<std::string, std::string> runCaseAttributes(const RunCase& c) {
  std::map<std::string, std::string> a;
  a["case.file"] = c.file;
  AttributeWriter top(a, ""), control(a, "control."), filters(a, "control.filters."), gains(a, "control.gains."),
      stop(a, "stop."), aero(a, "aero."), wind(a, "wind."), solver(a, "solver."), output(a, "output.");
  visitCaseTopFields(top, c);
  visitControlFields(control, c.control);
  visitFilterFields(filters, c.control.filters);
  visitB4Fields(gains, c.control.gains.params());  // the steps form as stepSchedule mapped it
  visitStopFields(stop, c.stop);
  const bool clamp = c.stop.rule == StopRule::clamp1967;
  visitStopRuleField(stop, clamp);
  visitAeroSection(aero, c);
  visitWindFields(wind, c.wind);
  for (const auto& [name, v] : c.initial.values) a["initial." + name] = text(v);
  visitSolverKindField(solver, c);
  a["solver.accel"] = nameOf(kAccel, c.options.accel);
  a["solver.integrator"] = integratorName(c);
  visitSolverCommonFields(solver, c);
  visitIntegratorFields(solver, c, c.solver);
  if (c.solver == SolverKind::Rkg) a["solver.output_dt"] = text(c.rkg.output_dt);  // derived from dt_out
  visitOutputFields(output, c);
  return a;
}

WindAngleSource windAngleSource(const RunCase& c, WindSetup* resolved) {
  if (c.wind.kind == "none") return {};
  return [c, resolved](const ReferenceTrajectory& traj, const std::vector<double>& times, std::string& description) {
    try {
      const WindSpec spec = readWindSpec(c.wind);
      const WindSetup setup = buildWindSetup(spec, &traj);
      description = setup.description;
      if (resolved) *resolved = setup;
      // alpha_w at the given knots plus every profile breakpoint crossed (alphaWTable adds them).
      return makeWindExcitation(spec, setup, traj).alphaWTable(times);
    } catch (const InputError& e) {  // the profile file's own error, located in the case as well
      throw InputError(c.file, "wind.profile", 0, e.what());
    } catch (const std::exception& e) {
      throw InputError(c.file, "wind", 0, e.what());
    }
  };
}

namespace {

// A case read without t_final (a study file may supply it) cannot be run as it is.
void requireSpan(const RunCase& c) {
  if (!(c.t_final > c.t0))
    throw InputError(c.file, "t_final", 0, "missing or not > t0 = " + formatNumber(c.t0, 10) + " s: a run needs an end time");
}

// [t0, t_final] inside the nodes [first, last] of the case's tables (from `source`).
void checkSpan(const RunCase& c, double first, double last, const std::string& source) {
  if (c.t0 < first || c.t_final > last)
    throw InputError(c.file, c.t0 < first ? "t0" : "t_final", 0,
                     "[" + formatNumber(c.t0, 10) + ", " + formatNumber(c.t_final, 10) + "] s leaves the vehicle's time nodes [" +
                         formatNumber(first, 10) + ", " + formatNumber(last, 10) + "] s (" + source + ")");
}

}  // namespace

DataProgramResult runCaseDataProgram(const RunCase& c, int threads, bool span_only) {
  requireSpan(c);
  if (!c.coefficient_file.empty()) {
    CoefficientFile f = loadCoefficientsFor(c.coefficient_file, c.vehicle, c.variant);
    checkSpan(c, f.data.trajectory.t.front(), f.data.trajectory.t.back(), c.coefficient_file);
    return std::move(f.data);
  }
  const VehicleDescription v = readVehicleToml(c.vehicle);  // readRunCase resolved it against the case file
  checkSpan(c, v.nodes.front(), v.nodes.back(), c.vehicle);
  DataProgramOptions o;
  o.threads = threads;
  if (span_only && c.interp == Interp::Linear) o.t_begin = c.t0, o.t_end = c.t_final;  // a natural spline is global
  try {
    return runDataProgram(v, c.variant, o);
  } catch (const std::domain_error& e) {
    throw InputError(c.vehicle, "", 0, e.what());
  }
}

Problem buildCaseProblem(const RunCase& c) { return buildCaseProblem(c, runCaseDataProgram(c)); }

Problem buildCaseProblem(const RunCase& c, DataProgramResult data, WindSetup* resolved) {
  requireSpan(c);
  try {
    return buildProblem(c, std::move(data), windAngleSource(c, resolved));
  } catch (const CaseError& e) {
    throw InputError(e.inVehicle() ? c.vehicle : c.file, e.key(), 0, e.what());
  }
}

}  // namespace lvsim
