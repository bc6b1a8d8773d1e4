#include "lvsim/study/study_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "lvsim/io/h5file.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/solvers/arkode_integrator.hpp"
#include "lvsim/model/format.hpp"
#include "lvsim/sim/case_fields.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------- reading ----------------

// The integrator and stop names of the case file (sim/case_fields.hpp), and the study's own. The
// study lists only the integrators a study runs, and its method order fixes study.h5's method codes
// (0 adams, 1 bdf).
const Names<SolverKind> kSolver{{"cvode", SolverKind::Cvode}, {"arkode", SolverKind::Arkode}, {"rkg", SolverKind::Rkg}};
const Names<CvodeMethod> kMethod{{"adams", CvodeMethod::adams}, {"bdf", CvodeMethod::bdf}};
const Names<AtolPolicy> kAtol{{"scalar", AtolPolicy::scalar}, {"scaled", AtolPolicy::scaled}};
const Names<JacobianKind>& kJac = jacobianNames();
const Names<LinearSolverKind>& kLinSol = linearSolverNames();
const Names<bool> kOnOff{{"off", false}, {"on", true}};
const Names<RkgCoefficients>& kCoef = rkgCoefficientNames();
const Names<StopRule>& kRule = stopRuleNames();

template <class E>
E named(const TomlSection& s, const std::string& key, const std::string& v, const Names<E>& names) {
  std::string list;
  for (const auto& [n, e] : names) {
    if (v == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  s.fail(key, "unknown value '" + v + "' (" + list + ")");
}

template <class E>
E pick(const TomlSection& s, const std::string& key, const Names<E>& names, E fallback) {
  return s.has(key) ? named(s, key, s.string(key), names) : fallback;
}

// A non-empty array of names (an absent key keeps `fallback`).
template <class E>
std::vector<E> pickList(const TomlSection& s, const std::string& key, const Names<E>& names,
                        std::vector<E> fallback) {
  if (!s.has(key)) return fallback;
  std::vector<E> out;
  for (const std::string& v : s.strings(key)) out.push_back(named(s, key, v, names));
  if (out.empty()) s.fail(key, "empty list");
  return out;
}

double positive(const TomlSection& s, const std::string& key) {
  const double v = s.number(key);
  if (!(v > 0) || !std::isfinite(v)) s.fail(key, "must be a finite number > 0");
  return v;
}

std::vector<double> positiveList(const TomlSection& s, const std::string& key) {
  const std::vector<double> v = s.numbers(key);
  if (v.empty()) s.fail(key, "empty list");
  for (double x : v)
    if (!(x > 0)) s.fail(key, "every entry must be > 0");
  return v;
}

std::vector<int> orderList(const TomlSection& s, const std::string& key) {
  if (!s.has(key)) return {0};
  std::vector<int> out;
  for (double x : s.numbers(key)) {
    if (x != std::floor(x) || x < 0 || x > 12) s.fail(key, "every entry must be an integer 0..12 (0: default)");
    out.push_back(static_cast<int>(x));
  }
  if (out.empty()) s.fail(key, "empty list");
  return out;
}

// RKG's output grid must be a whole number of steps (runRkg's rule).
void checkDivides(const TomlSection& s, const std::string& key, double dt, double dt_out) {
  const double m = std::round(dt_out / dt);
  if (m < 1 || std::abs(m * dt - dt_out) > 1e-9 * dt_out)
    s.fail(key, "step " + formatNumber(dt, 6) + " s does not divide dt_out = " + formatNumber(dt_out, 6) + " s");
}

StudyMethod readMethod(const TomlSection& s, double dt_out) {
  StudyMethod m;
  m.solver = named(s, "solver", s.string("solver"), kSolver);
  if (m.solver == SolverKind::Rkg) {
    m.coefficients = pick(s, "coefficients", kCoef, RkgCoefficients::Exact);
    m.rule = pick(s, "rule", kRule, StopRule::held);
    m.dt = positive(s, "dt");
    checkDivides(s, "dt", m.dt, dt_out);
  } else if (m.solver == SolverKind::Arkode) {
    m.table = s.string("table");
    const ArkodeTable* t = findArkodeTable(m.table);
    if (!t) s.fail("table", "unknown ARKODE table '" + m.table + "' (known: " + arkodeTableList() + ")");
    if (t->embedded_order == 0) s.fail("table", "'" + m.table + "' has no embedding (a reference needs error control)");
    m.rtol = positive(s, "rtol");
    m.atol = pick(s, "atol", kAtol, AtolPolicy::scaled);
  } else {
    m.method = named(s, "method", s.string("method"), kMethod);
    m.rtol = positive(s, "rtol");
    m.atol = pick(s, "atol", kAtol, AtolPolicy::scaled);
    m.jacobian = pick(s, "jacobian", kJac, JacobianKind::analytic);
    m.linear_solver = pick(s, "linear_solver", kLinSol, LinearSolverKind::dense);
    if (s.has("max_order")) {
      const long q = s.integer("max_order");
      if (q < 0 || q > 12) s.fail("max_order", "must be 0 (default) .. 12");
      m.max_order = static_cast<int>(q);
    }
    m.stald = pick(s, "stald", kOnOff, false);
  }
  if (const std::string why = inapplicable(m); !why.empty()) s.fail("solver", why);
  s.finish();
  return m;
}

StudyReference readReference(const TomlSection& s, double dt_out) {
  StudyReference r;
  r.methods = {readMethod(s.section("a"), dt_out), readMethod(s.section("b"), dt_out)};
  if (runKey(r.methods[0]) == runKey(r.methods[1])) s.fail("b", "the two solutions must be computed differently");
  r.resolve = positive(s, "resolve");
  if (s.has("event_resolve")) r.event_resolve = positive(s, "event_resolve");
  if (s.has("first_pass_rtol")) r.first_pass_rtol = positive(s, "first_pass_rtol");
  s.finish();
  return r;
}

CvodeBlock readBlock(const TomlSection& s, AtolPolicy default_atol) {
  CvodeBlock b;
  b.atol = {default_atol};
  b.methods = pickList(s, "method", kMethod, {});
  if (b.methods.empty()) s.fail("method", "missing key");
  b.rtol = positiveList(s, "rtol");
  b.atol = pickList(s, "atol", kAtol, b.atol);
  b.jacobian = pickList(s, "jacobian", kJac, b.jacobian);
  b.linear_solver = pickList(s, "linear_solver", kLinSol, b.linear_solver);
  b.max_order = orderList(s, "max_order");
  b.stald = pickList(s, "stald", kOnOff, b.stald);
  s.finish();
  return b;
}

void readGrid(const TomlSection& root, StudySpec& spec) {
  // A stiffness study has no first pass: its runs use the scalar atol.
  const bool stiffness = spec.kind == "stiffness";
  if (root.has("grid"))
    for (const TomlSection& b : root.sections("grid")) {
      spec.grid.blocks.push_back(readBlock(b, stiffness ? AtolPolicy::scalar : AtolPolicy::scaled));
      for (AtolPolicy p : spec.grid.blocks.back().atol)
        if (stiffness && p != AtolPolicy::scalar)
          b.fail("atol", "a stiffness study's runs use the scalar atol (it has no first pass)");
    }
  if (!stiffness && root.has("rkg")) {
    const TomlSection s = root.section("rkg");
    spec.grid.rkg_coefficients = pickList(s, "coefficients", kCoef, {RkgCoefficients::Exact});
    spec.grid.rkg_rules = pickList(s, "rule", kRule, {StopRule::held});
    spec.grid.rkg_dt = positiveList(s, "dt");
    for (double dt : spec.grid.rkg_dt) checkDivides(s, "dt", dt, spec.base.driver.dt_out);
    s.finish();
  }
  std::size_t skipped = 0;
  if (expandGrid(spec.grid, &skipped).empty())
    root.fail("grid", skipped ? "every setting of the grid is inapplicable"
                              : stiffness ? "empty grid: no [[grid]] block" : "empty grid: no [[grid]] block and no [rkg]");
}

std::string text(double v) { return formatNumber(v, 17); }

// ---------------- the study HDF5 file ----------------

// The settings of a CVODE run apart from rtol: one `config` row of /cvode.
std::string configKey(const StudyMethod& m) {
  StudyMethod k = m;
  k.rtol = 0;
  return runKey(k);
}

struct Axis {
  std::vector<double> values;  // sorted descending (rtol: loose to tight; dt: large to small)
  std::size_t index(double v) const {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
  }
};

Axis axisOf(std::vector<double> v) {
  std::sort(v.begin(), v.end(), std::greater<>());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return {v};
}

const char* kCostKeys[] = {"steps", "rhs_evals", "rhs_evals_ls", "rhs_total", "jac_evals", "lin_setups",
                           "err_test_fails", "nonlin_conv_fails", "root_evals", "events", "segments",
                           "chatter", "event_count_diff", "event_err_contact", "event_err_release",
                           "event_err_aero", "event_err_max"};

const std::map<std::string, std::string> kLongNames = {
    {"steps", "internal steps"},
    {"rhs_evals", "right-hand side evaluations by the integrator"},
    {"rhs_evals_ls", "right-hand side evaluations for difference-quotient Jacobians"},
    {"rhs_total", "all right-hand side evaluations (rhs_evals + rhs_evals_ls)"},
    {"jac_evals", "Jacobian evaluations"},
    {"lin_setups", "linear solver setups (LU factorizations)"},
    {"err_test_fails", "local error test failures"},
    {"nonlin_conv_fails", "nonlinear solver convergence failures"},
    {"root_evals", "root (witness) function evaluations"},
    {"events", "events recorded"},
    {"segments", "integration segments (restarts + 1)"},
    {"chatter", "1 if the run stopped at the chattering guard"},
    {"event_count_diff", "sum over event kinds of |n - n_ref| (missed or extra events)"},
    {"event_err_contact", "max |t - t_ref| of the matched contacts (stick_pos, stick_neg, graze), s"},
    {"event_err_release", "max |t - t_ref| of the matched releases, s"},
    {"event_err_aero", "max |t - t_ref| of the matched aero switches, s"},
    {"event_err_max", "max |t - t_ref| over every matched state event, s"},
    {"max_rel_peak", "max over time and states of |error| / peak"},
    {"rms_rel", "RMS over states of (RMS over time of the error) / peak"},
    {"final_rel_peak", "max over states of |error at t_final| / peak"},
    {"scd", "significant correct digits at t_final (Bari): -log10 max |e|/|ref|"},
    {"mescd", "mixed-error significant correct digits at t_final (Bari)"}};

double metric(const GroupErrors& e, const std::string& name) {
  if (name == "max_rel_peak") return e.max_rel_peak;
  if (name == "rms_rel") return e.rms_rel;
  if (name == "final_rel_peak") return e.final_rel_peak;
  if (name == "scd") return e.scd;
  return e.mescd;
}
const char* kMetrics[] = {"max_rel_peak", "rms_rel", "final_rel_peak", "scd", "mescd"};

// 2-D tables [rows, cols] of every cost and error of the runs placed at (row(i), col(i)); cells
// with no run are NaN.
void writeTables(H5Writer& w, const std::string& g, const std::array<std::string, 2>& scales, std::size_t rows,
                 std::size_t cols, const std::vector<std::pair<std::size_t, std::size_t>>& cell,
                 const std::vector<const StudyRunResult*>& res) {
  auto table = [&](const std::string& name, const std::string& units, const std::string& long_name, auto value) {
    std::vector<double> d(rows * cols, kNaN);
    for (std::size_t i = 0; i < res.size(); ++i) d[cell[i].first * cols + cell[i].second] = value(*res[i]);
    w.write2D(g, name, scales, d, units, long_name);
  };
  table("status", "1", "1 ok, 0 failed, NaN not in the grid", [](const StudyRunResult& r) { return r.ok ? 1.0 : 0.0; });
  table("cpu_s", "s", "thread CPU time of the integration, median over the repeats (not reproducible)",
        [](const StudyRunResult& r) { return r.cpu_s; });
  for (const char* k : kCostKeys)
    table(k, "1", kLongNames.at(k), [k](const StudyRunResult& r) { return r.stats.count(k) ? r.stats.at(k) : kNaN; });
  for (std::size_t gi = 0; gi < kNumStateGroups; ++gi)
    for (const char* m : kMetrics) {
      const std::string grp = toString(static_cast<StateGroup>(gi));
      table(std::string(m) + "_" + grp, "1", kLongNames.at(m) + ", states: " + grp,
            [gi, m](const StudyRunResult& r) { return metric(r.errors[gi], m); });
    }
}

template <class E>
std::string meanings(const Names<E>& names) {
  std::string s;
  for (const auto& [n, e] : names) s += (s.empty() ? "" : " ") + std::string(n);
  return s;
}

void writeCodes(H5Writer& w, const std::string& g, const std::string& name, const std::string& scale,
                const std::vector<std::int8_t>& v, const std::string& long_name, const std::string& flag_meanings) {
  w.writeSeries(g, name, scale, v, "1", long_name);
  std::vector<std::int8_t> values;
  std::istringstream is(flag_meanings);
  std::string word;
  for (std::int8_t k = 0; is >> word; ++k) values.push_back(k);
  w.setInt8ArrayAttr(g + "/" + name, "flag_values", values);
  w.setStringAttr(g + "/" + name, "flag_meanings", flag_meanings);
}

void writeCvode(H5Writer& w, const StudySpec& spec, const std::vector<StudyMethod>& runs,
                const std::vector<StudyRunResult>& results) {
  std::vector<std::string> keys;
  std::vector<StudyMethod> configs;
  std::vector<double> rtols;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].solver != SolverKind::Cvode) continue;
    idx.push_back(i);
    rtols.push_back(runs[i].rtol);
    if (std::find(keys.begin(), keys.end(), configKey(runs[i])) == keys.end())
      keys.push_back(configKey(runs[i])), configs.push_back(runs[i]);
  }
  if (idx.empty()) return;
  const std::string g = "cvode";
  const Axis rtol = axisOf(rtols);
  std::vector<std::int32_t> config_index;
  for (std::size_t k = 0; k < configs.size(); ++k) config_index.push_back(static_cast<std::int32_t>(k));
  w.writeScale(g, "config", config_index, "1", "integrator setting apart from rtol (see the series over config)");
  w.writeScale(g, "rtol", rtol.values, "1", "relative tolerance");
  std::vector<std::int8_t> method, atol, jac, ls, stald;
  std::vector<std::int32_t> order;
  std::string labels;
  for (const StudyMethod& m : configs) {
    method.push_back(m.method == CvodeMethod::bdf), atol.push_back(m.atol == AtolPolicy::scaled);
    jac.push_back(m.jacobian == JacobianKind::dq), ls.push_back(m.linear_solver == LinearSolverKind::klu);
    stald.push_back(m.stald), order.push_back(m.max_order);
    labels += (labels.empty() ? "" : ";") + configKey(m);
  }
  writeCodes(w, g, "method", "config", method, "CVODE linear multistep method", meanings(kMethod));
  writeCodes(w, g, "atol_policy", "config", atol, "absolute tolerance policy", meanings(kAtol));
  writeCodes(w, g, "jacobian", "config", jac, "Jacobian", meanings(kJac));
  writeCodes(w, g, "linear_solver", "config", ls, "linear solver", meanings(kLinSol));
  writeCodes(w, g, "stald", "config", stald, "BDF stability-limit detection", meanings(kOnOff));
  w.writeSeries(g, "max_order", "config", order, "1", "maximum order (0: CVODE's default)");
  w.setStringAttr(g, "config_labels", labels);
  std::vector<std::pair<std::size_t, std::size_t>> cell;
  std::vector<const StudyRunResult*> res;
  for (std::size_t i : idx) {
    const auto k = static_cast<std::size_t>(std::find(keys.begin(), keys.end(), configKey(runs[i])) - keys.begin());
    cell.emplace_back(k, rtol.index(runs[i].rtol));
    res.push_back(&results[i]);
  }
  writeTables(w, g, {"config", "rtol"}, configs.size(), rtol.values.size(), cell, res);
  // Tolerance proportionality: slope of log10(error) against log10(rtol), per config and group.
  for (std::size_t gi = 0; gi < kNumStateGroups; ++gi) {
    std::vector<double> slope;
    for (std::size_t k = 0; k < configs.size(); ++k) {
      std::vector<double> x, y;
      for (std::size_t j = 0; j < res.size(); ++j)
        if (cell[j].first == k && res[j]->ok) x.push_back(runs[idx[j]].rtol), y.push_back(res[j]->errors[gi].max_rel_peak);
      slope.push_back(proportionalitySlope(x, y, spec.reference.resolve));
    }
    const std::string grp = toString(static_cast<StateGroup>(gi));
    w.writeSeries(g, "slope_" + grp, "config", slope, "1",
                  "d log10(max_rel_peak_" + grp + ") / d log10(rtol), errors >= resolve only");
  }
}

void writeRkg(H5Writer& w, const std::vector<StudyMethod>& runs, const std::vector<StudyRunResult>& results) {
  std::vector<double> dts;
  std::vector<std::size_t> idx;
  std::vector<std::pair<RkgCoefficients, StopRule>> settings;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].solver != SolverKind::Rkg) continue;
    idx.push_back(i), dts.push_back(runs[i].dt);
    const std::pair<RkgCoefficients, StopRule> s{runs[i].coefficients, runs[i].rule};
    if (std::find(settings.begin(), settings.end(), s) == settings.end()) settings.push_back(s);
  }
  if (idx.empty()) return;
  const std::string g = "rkg";
  const Axis dt = axisOf(dts);
  std::vector<std::int32_t> setting;
  std::vector<std::int8_t> coef, rule;
  for (const auto& [c, r] : settings) {
    setting.push_back(static_cast<std::int32_t>(setting.size()));
    coef.push_back(c == RkgCoefficients::Tables), rule.push_back(static_cast<std::int8_t>(r));
  }
  w.writeScale(g, "setting", setting, "1", "RKG setting apart from dt (see the series over setting)");
  w.writeScale(g, "dt", dt.values, "s", "fixed step");
  writeCodes(w, g, "coefficients", "setting", coef, "cascade coefficients", meanings(kCoef));
  writeCodes(w, g, "rule", "setting", rule, "gimbal-stop rule at step boundaries", meanings(kRule));
  std::vector<std::pair<std::size_t, std::size_t>> cell;
  std::vector<const StudyRunResult*> res;
  for (std::size_t i : idx) {
    const std::pair<RkgCoefficients, StopRule> s{runs[i].coefficients, runs[i].rule};
    cell.emplace_back(static_cast<std::size_t>(std::find(settings.begin(), settings.end(), s) - settings.begin()),
                      dt.index(runs[i].dt));
    res.push_back(&results[i]);
  }
  writeTables(w, g, {"setting", "dt"}, settings.size(), dt.values.size(), cell, res);
}

void writeReference(H5Writer& w, const StudySpec& spec, const ReferenceSummary& ref) {
  const std::string g = "reference";
  std::vector<std::int32_t> state;
  std::string names;
  for (std::size_t i = 0; i < ref.names.size(); ++i)
    state.push_back(static_cast<std::int32_t>(i)), names += (names.empty() ? "" : " ") + ref.names[i];
  w.writeScale(g, "state", state, "1", "state index (names in the attribute state_names)");
  w.setStringAttr(g, "state_names", names);
  w.writeSeries(g, "first_pass_peak", "state", ref.first_pass_peak, "1",
                "max |state| of the first pass (SI units of the state); scaled atol = rtol * this");
  w.writeSeries(g, "peak", "state", ref.peak, "1", "max |state| of reference solution a (SI units of the state)");
  w.writeSeries(g, "final_value", "state", ref.final_value, "1", "reference solution a at t_final (SI units)");
  w.writeSeries(g, "agreement", "state", ref.agreement, "1", "max over time |b - a| / peak (solution b against a)");
  for (std::size_t gi = 0; gi < kNumStateGroups; ++gi)
    w.setDoubleAttr(g, std::string("agreement_") + toString(static_cast<StateGroup>(gi)), ref.group_agreement[gi]);
  w.setStringAttr(g, "solution_a", describe(spec.reference.methods[0]));
  w.setStringAttr(g, "solution_b", describe(spec.reference.methods[1]));
  w.setDoubleAttr(g, "resolve", spec.reference.resolve);
  if (spec.reference.event_resolve > 0) w.setDoubleAttr(g, "event_resolve", spec.reference.event_resolve);
  w.setDoubleAttr(g, "first_pass_rtol", spec.reference.first_pass_rtol);
  const EventErrors& e = ref.event_agreement;
  w.setIntAttr(g, "n_events", static_cast<std::int64_t>(ref.events.size()));
  for (const auto& [name, v] : {std::pair<const char*, double>{"contact", e.contact}, {"release", e.release},
                                {"aero", e.aero}, {"max", e.max}, {"count_diff", e.count_diff}})
    w.setDoubleAttr(g, std::string("event_agreement_") + name, v);
  if (ref.events.empty()) return;
  std::vector<double> t;
  std::vector<std::int32_t> index;
  std::string kinds;
  for (const TimedEvent& ev : ref.events) {
    index.push_back(static_cast<std::int32_t>(t.size())), t.push_back(ev.t);
    kinds += (kinds.empty() ? "" : " ") + ev.kind;
  }
  w.writeScale(g, "event", index, "1", "event index of reference solution a");
  w.writeSeries(g, "event_t", "event", t, "s", "event times of reference solution a");
  w.setStringAttr(g + "/event_t", "kinds", kinds);
}

constexpr long kMaxFrozenTimes = 100000;

// The frozen times of a stiffness study: `every` = DT (t0, t0 + DT, ... up to t_final, and t_final)
// or an increasing list `times` inside [t0, t_final].
std::vector<double> readFrozenTimes(const TomlSection& root, const RunCase& b) {
  const std::string span = "[" + text(b.t0) + ", " + text(b.t_final) + "] s";
  if (root.has("every") == root.has("times")) root.fail("every", "give exactly one of 'every' (s) and 'times' (list, s)");
  std::vector<double> t;
  if (root.has("every")) {
    const double dt = positive(root, "every");
    if ((b.t_final - b.t0) / dt > kMaxFrozenTimes)
      root.fail("every", "more than " + std::to_string(kMaxFrozenTimes) + " frozen times over " + span);
    for (long k = 0; b.t0 + static_cast<double>(k) * dt < b.t_final - 1e-9 * dt; ++k)
      t.push_back(b.t0 + static_cast<double>(k) * dt);
    t.push_back(b.t_final);
    return t;
  }
  t = root.numbers("times");
  if (t.empty()) root.fail("times", "empty list");
  if (t.size() > static_cast<std::size_t>(kMaxFrozenTimes)) root.fail("times", "more than " + std::to_string(kMaxFrozenTimes) + " times");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= b.t0 && t[i] <= b.t_final)) root.fail("times", "t = " + text(t[i]) + " s is outside the span " + span);
    if (i > 0 && !(t[i] > t[i - 1])) root.fail("times", "times must increase (t = " + text(t[i]) + " s)");
  }
  return t;
}

}  // namespace

StudySpec readStudy(const std::string& file, const std::string& kind) {
  const toml::table doc = parseTomlFile(file);
  const TomlSection root(doc, file, "");
  StudySpec spec;
  spec.file = file;
  spec.kind = root.string("kind");
  if (spec.kind != kind) root.fail("kind", "the file is a '" + spec.kind + "' study, not '" + kind + "'");
  if (kind != "accuracy" && kind != "rkg-order" && kind != "events" && kind != "stiffness")
    root.fail("kind", "unknown study kind '" + kind + "' (accuracy, events, rkg-order, stiffness)");
  const fs::path c = root.string("case");
  const fs::path full = c.is_absolute() ? c : fs::path(file).parent_path() / c;
  if (!fs::is_regular_file(full)) root.fail("case", "file not found: " + full.string());
  spec.base = readRunCase(full.string());
  RunCase& b = spec.base;
  if (root.has("t_final")) {
    const double t = root.number("t_final");
    if (!(t > b.t0) || (b.t_final > 0 && t > b.t_final))
      root.fail("t_final", "must lie in (t0, the case's t_final] = (" + text(b.t0) + ", " + text(b.t_final) + "]");
    b.t_final = t;
  }
  b.driver.dt_out = root.has("dt_out") ? positive(root, "dt_out") : (b.driver.dt_out > 0 ? b.driver.dt_out : 0.1);
  b.driver.sample_steps = false;
  b.eigen_dt = 0;
  spec.scalar_atol = root.has("atol") ? positive(root, "atol") : b.cvode.atol;
  if (kind == "stiffness") {  // no reference, no repeats (no CPU times), no RKG sweep
    spec.frozen_times = readFrozenTimes(root, b);
    readGrid(root, spec);
    root.finish();
    return spec;
  }
  if (root.has("repeats")) {
    const long r = root.integer("repeats");
    if (r < 1 || r > 99) root.fail("repeats", "must be 1..99");
    spec.repeats = static_cast<int>(r);
  }
  spec.reference = readReference(root.section("reference"), b.driver.dt_out);
  if ((kind == "events") != (spec.reference.event_resolve > 0))
    root.fail("reference.event_resolve", kind == "events" ? "missing key (the smallest event-time error reported, s)"
                                                          : "applies to kind events only");
  readGrid(root, spec);
  if (kind == "rkg-order" && (!spec.grid.blocks.empty() || spec.grid.rkg_dt.empty()))
    root.fail(spec.grid.blocks.empty() ? "rkg" : "grid", "an rkg-order study has an [rkg] sweep and no [[grid]] block");
  root.finish();
  return spec;
}

std::string studyFingerprint(const StudySpec& spec) {
  std::ostringstream os;
  os << "kind = " << spec.kind << "\nscalar_atol = " << text(spec.scalar_atol) << "\nrepeats = " << spec.repeats
     << "\nreference.a = " << describe(spec.reference.methods[0]) << "\nreference.b = "
     << describe(spec.reference.methods[1]) << "\nreference.first_pass_rtol = " << text(spec.reference.first_pass_rtol)
     << "\n";
  for (const auto& [k, v] : runCaseAttributes(spec.base))
    if (k != "case.file") os << "case " << k << " = " << v << "\n";
  // A stiffness run's h lambda is placed in the slots tracked over the frozen times.
  for (double t : spec.frozen_times) os << "frozen_time = " << text(t) << "\n";
  return os.str();
}

H5StudyStore::H5StudyStore(std::string dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }

std::string H5StudyStore::path(const StudyMethod& m) const { return dir_ + "/" + runKey(m) + ".h5"; }

bool H5StudyStore::load(const StudyMethod& m, StudyRunResult& out) {
  const std::string p = path(m);
  if (!fs::exists(p)) return false;
  const H5Reader f(p);
  out = {};
  out.ok = f.intAttr("/", "ok") != 0;
  out.message = f.stringAttr("/", "message");
  out.failure_time = f.doubleAttr("/", "failure_time");
  out.cpu_s = f.doubleAttr("/", "cpu_s");
  std::istringstream keys(f.stringAttr("/", "stat_keys"));
  for (std::string k; keys >> k;) out.stats[k] = f.doubleAttr("/", "stat_" + k);
  for (std::size_t gi = 0; gi < kNumStateGroups; ++gi) {
    const std::string grp = toString(static_cast<StateGroup>(gi));
    GroupErrors& e = out.errors[gi];
    for (auto [name, field] : {std::pair{"max_rel_peak", &e.max_rel_peak}, {"rms_rel", &e.rms_rel},
                               {"final_rel_peak", &e.final_rel_peak}, {"scd", &e.scd}, {"mescd", &e.mescd}})
      *field = f.doubleAttr("/", std::string(name) + "_" + grp);
  }
  return true;
}

void H5StudyStore::save(const StudyMethod& m, const StudyRunResult& r) {
  H5Writer w(path(m));
  w.setStringAttr("/", "setting", describe(m));
  w.setIntAttr("/", "ok", r.ok ? 1 : 0);
  w.setStringAttr("/", "message", r.message);
  w.setDoubleAttr("/", "failure_time", r.failure_time);
  w.setDoubleAttr("/", "cpu_s", r.cpu_s);
  std::string keys;
  for (const auto& [k, v] : r.stats) {
    keys += (keys.empty() ? "" : " ") + k;
    w.setDoubleAttr("/", "stat_" + k, v);
  }
  w.setStringAttr("/", "stat_keys", keys);
  for (std::size_t gi = 0; gi < kNumStateGroups; ++gi)
    for (const char* name : kMetrics)
      w.setDoubleAttr("/", std::string(name) + "_" + toString(static_cast<StateGroup>(gi)), metric(r.errors[gi], name));
  w.commit();
}

void writeStudyH5(const std::string& path, const StudySpec& spec, const std::vector<StudyMethod>& runs,
                  const std::vector<StudyRunResult>& results, const ReferenceSummary& ref, std::size_t skipped,
                  const ProvenanceAttrs& prov) {
  H5Writer w(path);
  writeProvenance(w, prov);  // input texts as datasets (io/h5file.hpp)
  w.setStringAttr("/", "study_kind", spec.kind);
  w.setStringAttr("/", "study_file", spec.file);
  w.setStringAttr("/", "case_file", spec.base.file);
  w.setDoubleAttr("/", "t0", spec.base.t0);
  w.setDoubleAttr("/", "t_final", spec.base.t_final);
  w.setDoubleAttr("/", "dt_out", spec.base.driver.dt_out);
  w.setDoubleAttr("/", "scalar_atol", spec.scalar_atol);
  w.setIntAttr("/", "repeats", spec.repeats);
  w.setIntAttr("/", "n_runs", static_cast<std::int64_t>(runs.size()));
  w.setIntAttr("/", "n_skipped_inapplicable", static_cast<std::int64_t>(skipped));
  std::string failed;
  std::int64_t n_failed = 0;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!results[i].ok) ++n_failed, failed += (failed.empty() ? "" : "\n") + describe(runs[i]) + ": " + results[i].message;
  w.setIntAttr("/", "n_failed", n_failed);
  w.setStringAttr("/", "failed_runs", failed);
  for (const auto& [k, v] : runCaseAttributes(spec.base)) w.setStringAttr("/", "case." + k, v);
  writeReference(w, spec, ref);
  writeCvode(w, spec, runs, results);
  writeRkg(w, runs, results);
  w.commit();
}

}  // namespace lvsim
