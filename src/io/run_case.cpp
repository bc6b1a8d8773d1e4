#include "lvsim/io/run_case.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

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

// ---------------- named choices (one table for parsing and for printing) ----------------

// The enums of the model read here; the integrators' and the stop's are with their field lists
// (sim/case_fields.hpp).
const Names<NotchOption> kNotch{{"A", NotchOption::A}, {"B", NotchOption::B}, {"C", NotchOption::C}};
// [stop] rule restates the one stop rule (solver.rule) from the model's side: clamp or events.
const Names<bool> kStopClamp{{"event", false}, {"1967-clamp", true}};
const Names<AccelMethod> kAccel{
    {"lu", AccelMethod::LU}, {"cascade-exact", AccelMethod::CascadeExact}, {"cascade-tables", AccelMethod::CascadeTables}};

template <class E>
E pick(const TomlSection& s, const std::string& key, const Names<E>& names, E fallback) {
  if (!s.has(key)) return fallback;
  const std::string v = s.string(key);
  std::string list;
  for (const auto& [n, e] : names) {
    if (v == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  s.fail(key, "unknown value '" + v + "' (" + list + ")");
}

std::string text(double v);  // shortest round-trip text (attributes section)
std::string text(bool b);
std::string text(const std::vector<double>& v);

// ---------------- small readers ----------------

bool flagOr(const TomlSection& s, const std::string& key, bool fallback) {
  return s.has(key) ? s.boolean(key) : fallback;
}

double numberOr(const TomlSection& s, const std::string& key, double fallback) {
  return s.has(key) ? s.number(key) : fallback;
}

// The file named by `key` must be a regular file. The non-throwing query: a name the system
// rejects (too long, found by fuzzing) is this one-line error, not a filesystem_error.
void requireNamedFile(const TomlSection& s, const std::string& key, const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    s.fail(key, "file not found: " + file.string() + (ec ? " (" + ec.message() + ")" : ""));
}

// A file named relative to the case file's directory; it must exist.
std::string existingFile(const TomlSection& s, const std::string& key) {
  const fs::path p = s.string(key);
  const fs::path full = p.is_absolute() ? p : fs::path(s.file()).parent_path() / p;
  requireNamedFile(s, key, full);
  return full.string();
}

// The sub-table `key` of s, or an empty table when absent (all its defaults apply).
TomlSection optionalSection(const TomlSection& s, const std::string& key) {
  static const toml::table empty;
  return s.has(key) ? s.section(key) : TomlSection(empty, s.file(), s.keyPath(key));
}

// ---------------- the field lists' visitors (sim/case_fields.hpp) ----------------

Kind kindOfUnit(const char* unit) {  // the units a field list reads as {value, units}
  const std::string u = unit;
  if (u == "rad") return Kind::Angle;
  if (u == "rad/s") return Kind::Frequency;
  throw std::logic_error(std::string("case field list: no quantity kind for unit '") + unit + "'");
}

// Reads the listed fields of one section; an absent key keeps the struct's default. Each key read
// is marked, so the section's finish() rejects every key no list names.
class FieldReader {
 public:
  explicit FieldReader(const TomlSection& s) : s_(s) {}
  void number(const Field& f, double& x, Range r) const {
    if (f.required || s_.has(f.key)) x = s_.number(f.key);
    if (r == Range::positive && (f.required || s_.has(f.key)) && !(x > 0)) s_.fail(f.key, "must be > 0");
    if (r == Range::nonNegative && x < 0) s_.fail(f.key, "must be >= 0");
  }
  void quantity(const Field& f, double& x) const {
    if (s_.has(f.key)) x = s_.quantity(f.key, kindOfUnit(f.unit));
  }
  template <class I>
  void integer(const Field& f, I& x, long lowest) const {
    if (s_.has(f.key)) x = static_cast<I>(s_.integer(f.key, lowest, std::numeric_limits<int>::max()));
  }
  void flag(const Field& f, bool& x) const { x = flagOr(s_, f.key, x); }
  template <class E>
  void choice(const Field& f, E& x, const Names<E>& names) const { x = pick(s_, f.key, names, x); }
  void text(const Field& f, std::string& x) const {
    if (s_.has(f.key)) x = s_.string(f.key);
  }
  void tolerance(const Field& f, double& x, std::vector<double>& per_state) const {
    if (!s_.isArray(f.key)) return number(f, x, Range::positive);
    per_state = s_.numbers(f.key);
    if (per_state.empty()) s_.fail(f.key, "empty array");
    for (double a : per_state)
      if (!(a > 0)) s_.fail(f.key, "every entry must be > 0");
  }

 private:
  const TomlSection& s_;
};

// Writes the listed fields as /config attributes "PREFIX.key" -> text.
class AttributeWriter {
 public:
  AttributeWriter(std::map<std::string, std::string>& a, std::string prefix) : a_(a), prefix_(std::move(prefix)) {}
  void number(const Field& f, double x, Range) { put(f, lvsim::text(x)); }
  void quantity(const Field& f, double x) { put(f, lvsim::text(x)); }
  template <class I>
  void integer(const Field& f, I x, long) { put(f, std::to_string(x)); }
  void flag(const Field& f, bool x) { put(f, lvsim::text(x)); }
  template <class E>
  void choice(const Field& f, E x, const Names<E>& names) { put(f, nameOf(names, x)); }
  void text(const Field& f, const std::string& x) { put(f, x); }
  void tolerance(const Field& f, double x, const std::vector<double>& per_state) {
    put(f, per_state.empty() ? lvsim::text(x) : lvsim::text(per_state));
  }

 private:
  void put(const Field& f, std::string v) { a_[prefix_ + f.key] = std::move(v); }
  std::map<std::string, std::string>& a_;
  std::string prefix_;
};

// Sets the one listed field named `key` from command-line text (an override), with the field's own
// kind and range; errors name the option.
class FieldOverride {
 public:
  FieldOverride(std::string key, std::string value, std::string option)
      : key_(std::move(key)), value_(std::move(value)), option_(std::move(option)) {}
  void number(const Field& f, double& x, Range r) {
    if (key_ != f.key) return;
    found_ = true;
    std::string why;  // the message below says what is wrong for every kind of bad text
    const std::optional<double> v = parseDecimal(value_, &why);
    const bool ok = v && withinMagnitude(*v) && (r != Range::positive || *v > 0) && (r != Range::nonNegative || *v >= 0);
    if (!ok)
      fail(std::string("must be finite") + (r == Range::positive ? " and > 0" : r == Range::nonNegative ? " and >= 0" : "") +
           ", got " + value_);
    x = *v;
  }
  template <class E>
  void choice(const Field& f, E& x, const Names<E>& names) {
    if (key_ != f.key) return;
    found_ = true;
    for (const auto& [n, e] : names)
      if (value_ == n) {
        x = e;
        return;
      }
    fail("unknown value '" + value_ + "'");
  }
  void text(const Field& f, std::string& x) {
    if (key_ != f.key) return;
    found_ = true;
    x = value_;
  }
  template <class... Rest>
  void quantity(const Field&, Rest&&...) {}
  template <class... Rest>
  void integer(const Field&, Rest&&...) {}
  template <class... Rest>
  void flag(const Field&, Rest&&...) {}
  template <class... Rest>
  void tolerance(const Field&, Rest&&...) {}
  bool found() const { return found_; }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError("", option_, 0, what); }
  std::string key_, value_, option_;
  bool found_ = false;
};

// ---------------- [control] ----------------

struct FilterKey {
  const char* key;
  double FilterConstants::*member;
  bool frequency;
};
using FC = FilterConstants;
const FilterKey kFilterKeys[] = {
    {"zeta1", &FC::zeta1, false},   {"zeta2", &FC::zeta2, false},   {"zeta3", &FC::zeta3, false},
    {"zeta4", &FC::zeta4, false},   {"zeta5", &FC::zeta5, false},   {"zeta6", &FC::zeta6, false},
    {"zeta7", &FC::zeta7, false},   {"zeta8", &FC::zeta8, false},   {"omega1", &FC::omega1, true},
    {"omega2", &FC::omega2, true},  {"omega3", &FC::omega3, true},  {"omega4", &FC::omega4, true},
    {"omega5", &FC::omega5, true},  {"omega6", &FC::omega6, true},  {"omega7", &FC::omega7, true},
    {"omega8", &FC::omega8, true},  {"omega9", &FC::omega9, true},  {"omega_r1", &FC::omega_r1, true},
    {"omega_r2", &FC::omega_r2, true}, {"omega_a", &FC::omega_a, true}};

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
  for (const FilterKey& k : kFilterKeys)
    if (f.has(k.key)) c.*k.member = k.frequency ? f.quantity(k.key, Kind::Frequency) : f.number(k.key);
  const std::string filters = option == ControlOption::One ? "F_N, F_rg, F_a" : "F_pg, F_rg, F_a";
  for (const std::string& k : neededConstants(option, notch))
    if (!f.has(k)) f.fail(k, "missing key (needed by " + filters + " of Option " +
                                 std::to_string(static_cast<int>(option)) + ")");
  f.finish();
  return c;
}

using GP = GainScheduleParams;
struct GainKey {
  const char* key;
  double GP::*member;
};
const GainKey kGainKeys[] = {
    {"a_o", &GP::a_o},   {"a_o1", &GP::a_o1}, {"m_1", &GP::m_1},   {"a_o2", &GP::a_o2}, {"a_o3", &GP::a_o3},
    {"m_2", &GP::m_2},   {"a_o4", &GP::a_o4}, {"K_N", &GP::K_N},   {"K_N1", &GP::K_N1}, {"K_N2", &GP::K_N2},
    {"a_1", &GP::a_1},   {"a_11", &GP::a_11}, {"a_12", &GP::a_12}, {"g_20", &GP::g_20}, {"m_3", &GP::m_3},
    {"g_21", &GP::g_21}, {"g_22", &GP::g_22}, {"m_4", &GP::m_4},   {"g_3", &GP::g_3},   {"g_31", &GP::g_31},
    {"g_32", &GP::g_32}, {"g_4", &GP::g_4},   {"g_41", &GP::g_41}, {"g_42", &GP::g_42}, {"a_2", &GP::a_2},
    {"TGC1", &GP::TGC1}, {"TGC2", &GP::TGC2}, {"TGC3", &GP::TGC3}, {"TGC4", &GP::TGC4}, {"TGC5", &GP::TGC5},
    {"TGC6", &GP::TGC6}, {"TGC7", &GP::TGC7}, {"TGC8", &GP::TGC8}, {"TGC9", &GP::TGC9}};

GP readB4(const TomlSection& g) {
  GP p;
  for (const GainKey& k : kGainKeys)
    if (g.has(k.key)) p.*k.member = g.number(k.key);
  p.a2_equals_a0 = flagOr(g, "a2_equals_a0", false);
  return p;
}

// Step gains (one switch_times list for a0, a1 and a switching K_N) mapped by stepSchedule.
GP readSteps(const TomlSection& g) {
  const std::vector<double> times = g.has("switch_times") ? g.numbers("switch_times") : std::vector<double>{};
  const StepGain a0{times, g.numbers("a0")}, a1{times, g.numbers("a1")};
  StepGain K_N{{}, {1.0}};
  if (g.has("K_N")) K_N = g.isArray("K_N") ? StepGain{times, g.numbers("K_N")} : StepGain{{}, {g.number("K_N")}};
  GP p = stepSchedule(a0, a1, K_N);
  p.g_3 = numberOr(g, "g3", 0.0);
  p.g_4 = numberOr(g, "g4", 0.0);
  p.a_2 = numberOr(g, "a2", 0.0);
  p.a2_equals_a0 = flagOr(g, "a2_equals_a0", false);
  return p;
}

GainSchedule readGains(const TomlSection& control) {
  const TomlSection g = control.section("gains");
  const std::string form = g.string("form");
  if (form != "steps" && form != "B.4") g.fail("form", "unknown value '" + form + "' (steps, B.4)");
  try {
    GainSchedule s(form == "steps" ? readSteps(g) : readB4(g));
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
  const long option = s.integer("option", 1, 2);
  c.option = static_cast<ControlOption>(option);
  if (c.option == ControlOption::Two && s.has("notch")) s.fail("notch", "F_N exists in Option 1 only");
  c.notch = pick(s, "notch", kNotch, NotchOption::A);
  if (c.option == ControlOption::One && s.has("option2_printed_form"))
    s.fail("option2_printed_form", "applies to Option 2 only");
  c.option2_printed_form = flagOr(s, "option2_printed_form", false);
  c.use_integral = flagOr(s, "use_integral", false);
  c.actuator = flagOr(s, "actuator", true);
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
  const bool clamp = pick(s, "rule", kStopClamp, clampRun);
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

AeroConfig readAero(const TomlSection& s, RunCase& rc) {
  AeroConfig c;
  const FieldReader r(s);
  visitAeroFields(r, c);
  if (s.has("table")) {
    rc.aero_table = existingFile(s, "table");
    try {
      c.table = readAeroCsv(rc.aero_table);
    } catch (const std::exception& e) {  // InputError from the CSV reader or AeroTable2D's checks
      s.fail("table", e.what());
    }
  } else if (c.nonlinear) {
    s.fail("table", "missing key (nonlinear = true needs the C_N/x_cp table)");
  }
  if (!(c.alpha_down > 0 && c.alpha_down < c.alpha_up))
    s.fail(s.has("alpha_down") ? "alpha_down" : "alpha_up", "need 0 < alpha_down < alpha_up (hysteresis)");
  s.finish();
  return c;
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
  rc.solver = pick(s, "kind", solverKindNames(), SolverKind::Cvode);
  rejectForeignKeys(s, rc.solver);
  const FieldReader r(s);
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

void readTimes(const TomlSection& root, RunCase& rc) {
  rc.t0 = numberOr(root, "t0", 0.0);
  if (rc.t0 < 0) root.fail("t0", "must be >= 0 (flight time)");
  rc.t_final = numberOr(root, "t_final", 0.0);
  if (root.has("t_final") && !(rc.t_final > rc.t0))
    root.fail("t_final", "must be > t0 = " + text(rc.t0) + " s");
}

InitialState readInitial(const toml::table& doc, const TomlSection& root) {
  InitialState st;
  if (!root.has("initial")) return st;
  const TomlSection s = root.section("initial");
  for (const auto& [k, n] : *doc.get("initial")->as_table()) st.values[std::string(k.str())] = s.number(std::string(k.str()));
  return st;
}

// ---------------- attributes ----------------

std::string text(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  if (std::stod(os.str()) != v && std::isfinite(v)) {  // 15 digits do not round-trip: use 17
    os.str("");
    os.precision(17);
    os << v;
  }
  return os.str();
}

std::string text(bool b) { return b ? "true" : "false"; }

std::string text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + text(v[i]);
  return s + "]";
}

void controlAttributes(const ControlConfig& c, std::map<std::string, std::string>& a) {
  a["control.option"] = std::to_string(static_cast<int>(c.option));
  a["control.notch"] = nameOf(kNotch, c.notch);
  a["control.use_integral"] = text(c.use_integral);
  a["control.option2_printed_form"] = text(c.option2_printed_form);
  a["control.actuator"] = text(c.actuator);
  for (const FilterKey& k : kFilterKeys)
    a[std::string("control.filters.") + k.key] = text(c.filters.*k.member);
  const GP& p = c.gains.params();
  for (const GainKey& k : kGainKeys) a[std::string("control.gains.") + k.key] = text(p.*k.member);
  a["control.gains.a2_equals_a0"] = text(p.a2_equals_a0);
}

}  // namespace

RunCase readRunCase(const std::string& file) {
  const toml::table doc = parseTomlFile(file);
  const TomlSection root(doc, file, "");
  RunCase rc;
  rc.file = file;
  rc.vehicle = existingFile(root, "vehicle");
  const FieldReader top(root);
  visitTopFields(top, rc);
  if (root.has("coefficient_file")) rc.coefficient_file = existingFile(root, "coefficient_file");
  readTimes(root, rc);
  readSolver(optionalSection(root, "solver"), rc);  // first: [stop] and [output] depend on it
  rc.control = readControl(root.section("control"));
  rc.stop = readStop(optionalSection(root, "stop"), rc);
  rc.aero = readAero(optionalSection(root, "aero"), rc);
  if (root.has("wind")) {
    root.section("wind");  // marks the key, checks it is a table
    rc.wind = parseWindCase(*doc.get("wind")->as_table(), file);
    if (rc.wind.kind != "none") requireNamedFile(optionalSection(root, "wind"), "profile", rc.wind.profile_file);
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

std::map<std::string, std::string> runCaseAttributes(const RunCase& c) {
  std::map<std::string, std::string> a;
  a["case.file"] = c.file;
  a["vehicle"] = c.vehicle;
  AttributeWriter top(a, "");
  visitTopFields(top, c);
  if (c.coefficient_file.empty()) a.erase("coefficient_file");  // as in the case: absent = computed
  a["t0"] = text(c.t0);
  a["t_final"] = text(c.t_final);
  controlAttributes(c.control, a);
  AttributeWriter stop(a, "stop."), solver(a, "solver."), output(a, "output.");
  visitStopFields(stop, c.stop);
  a["stop.rule"] = nameOf(kStopClamp, c.stop.rule == StopRule::clamp1967);
  AttributeWriter aero(a, "aero.");
  visitAeroFields(aero, c.aero);
  a["aero.table"] = c.aero_table;
  a["wind.kind"] = c.wind.kind;
  a["wind.profile"] = c.wind.profile_file;
  a["wind.envelope"] = c.wind.envelope;
  a["wind.trigger"] = toString(c.wind.trigger);
  a["wind.h_ref"] = text(c.wind.h_ref);
  a["wind.plane"] = toString(c.wind.plane);
  a["wind.azimuth_deg"] = text(c.wind.azimuth_deg);
  a["wind.sign"] = text(c.wind.sign);
  for (const auto& [name, v] : c.initial.values) a["initial." + name] = text(v);
  a["solver.kind"] = nameOf(solverKindNames(), c.solver);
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

// [t0, t_final] inside the nodes [first, last] of the case's tables (from `source`).
void checkSpan(const RunCase& c, double first, double last, const std::string& source) {
  if (c.t0 < first || c.t_final > last)
    throw InputError(c.file, c.t0 < first ? "t0" : "t_final", 0,
                     "[" + formatNumber(c.t0, 10) + ", " + formatNumber(c.t_final, 10) + "] s leaves the vehicle's time nodes [" +
                         formatNumber(first, 10) + ", " + formatNumber(last, 10) + "] s (" + source + ")");
}

}  // namespace

DataProgramResult runCaseDataProgram(const RunCase& c, int threads, bool span_only) {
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
  try {
    return buildProblem(c, std::move(data), windAngleSource(c, resolved));
  } catch (const CaseError& e) {
    throw InputError(e.inVehicle() ? c.vehicle : c.file, e.key(), 0, e.what());
  }
}

}  // namespace lvsim
