#include "lvsim/io/wind_io.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>

#include "lvsim/io/case_schema.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/input_limits.hpp"
#include "lvsim/io/number.hpp"

namespace lvsim {

namespace {

constexpr double kFt = 0.3048;        // m, exact (international foot)
constexpr double kKt = 1852.0 / 3600;  // m/s, exact (international knot)
constexpr double kLbfPerFt2 = 4.4482216152605 / (kFt * kFt);  // Pa (lbf = 0.45359237 kg * g0)
constexpr double kDeg = 3.14159265358979323846 / 180.0;

long lineOf(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

// ---------------- TOML ----------------

class TomlReader {
 public:
  explicit TomlReader(std::string file) : file_(std::move(file)) {}

  const toml::table& table(const toml::table& parent, const std::string& key, const std::string& full) const {
    const toml::node* n = parent.get(key);
    if (!n) throw InputError(file_, full, lineOf(parent), "missing table");
    if (!n->is_table()) throw InputError(file_, full, lineOf(*n), "must be a table");
    return *n->as_table();
  }
  const toml::node& node(const toml::table& t, const std::string& key, const std::string& full) const {
    const toml::node* n = t.get(key);
    if (!n) throw InputError(file_, full, lineOf(t), "missing");
    return *n;
  }
  double number(const toml::table& t, const std::string& key, const std::string& full) const {
    return number(node(t, key, full), full);
  }
  double number(const toml::node& n, const std::string& full) const {
    const std::optional<double> v = tomlNumber(n);
    if (!v) throw InputError(file_, full, lineOf(n), n.is_number() ? "must be finite" : "must be a number");
    if (!withinMagnitude(*v)) throw InputError(file_, full, lineOf(n), std::string("magnitude above ") + kMaxMagnitudeText);
    return *v;
  }
  std::string string(const toml::table& t, const std::string& key, const std::string& full) const {
    const toml::node& n = node(t, key, full);
    if (!n.is_string()) throw InputError(file_, full, lineOf(n), "must be a string");
    return *n.value<std::string>();
  }
  std::vector<double> array(const toml::table& t, const std::string& key, const std::string& full) const {
    const toml::node& n = node(t, key, full);
    if (!n.is_array()) throw InputError(file_, full, lineOf(n), "must be an array of numbers");
    std::vector<double> v;
    for (const toml::node& e : *n.as_array()) v.push_back(number(e, full + "[" + std::to_string(v.size()) + "]"));
    return v;
  }
  void allowOnly(const toml::table& t, const std::string& prefix, const std::set<std::string>& keys) const {
    for (const auto& [k, n] : t)
      if (!keys.count(std::string(k.str())))
        throw InputError(file_, prefix + std::string(k.str()), lineOf(n), "unknown key");
  }
  Provenance provenance(const toml::table& t, const std::string& prefix) const {
    const toml::table& p = table(t, "provenance", prefix + "provenance");
    Provenance pr{string(p, "source", prefix + "provenance.source"), string(p, "grade", prefix + "provenance.grade")};
    static const std::set<std::string> grades{"P", "P-fig", "S", "D", "E", "R", "GAP"};
    if (!grades.count(pr.grade))
      throw InputError(file_, prefix + "provenance.grade", lineOf(*p.get("grade")),
                       "unknown grade '" + pr.grade + "' (P, P-fig, S, D, E, R, GAP)");
    return pr;
  }
  // Table1D with the error located at the table's line.
  Table1D table1D(const toml::table& t, const std::string& full, std::vector<double> x, std::vector<double> y,
                  double xscale) const {
    for (double& xi : x) xi *= xscale;
    try {
      return Table1D(std::move(x), std::move(y));
    } catch (const std::invalid_argument& e) {
      throw InputError(file_, full, lineOf(t), e.what());
    }
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

ShearTable readShear(const TomlReader& r, const toml::table& shear, const std::string& name, double exponent,
                     std::map<std::string, Provenance>& prov) {
  const std::string full = "shear." + name;
  const toml::table& t = r.table(shear, name, full);
  r.allowOnly(t, full + ".", {"provenance", "thickness_km", "speed_change_mps"});
  prov[full] = r.provenance(t, full + ".");
  ShearTable s;
  s.dW = r.table1D(t, full, r.array(t, "thickness_km", full + ".thickness_km"),
                   r.array(t, "speed_change_mps", full + ".speed_change_mps"), 1000.0);
  s.exponent = exponent;
  return s;
}

Gust readGust(const TomlReader& r, const toml::table& root, std::map<std::string, Provenance>& prov) {
  const toml::table& t = r.table(root, "gust", "gust");
  r.allowOnly(t, "gust.", {"provenance", "amplitude_mps", "thickness_m", "shape", "ramp_m"});
  prov["gust"] = r.provenance(t, "gust.");
  Gust g;
  g.amplitude = r.number(t, "amplitude_mps", "gust.amplitude_mps");
  g.thickness = r.number(t, "thickness_m", "gust.thickness_m");
  const std::string shape = r.string(t, "shape", "gust.shape");
  if (shape == "quasi_square") {
    g.shape = GustShape::QuasiSquare;
    g.ramp = r.number(t, "ramp_m", "gust.ramp_m");
  } else if (shape == "one_minus_cos") {
    g.shape = GustShape::OneMinusCos;
  } else {
    throw InputError(r.file(), "gust.shape", lineOf(*t.get("shape")),
                     "unknown shape '" + shape + "' (quasi_square, one_minus_cos)");
  }
  return g;
}

// ---------------- CSV ----------------

struct UnitColumn {
  std::string name;
  std::map<std::string, double> units;  // unit -> factor to SI
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') { f.push_back(trim(line.substr(start, i - start))); start = i + 1; }
  return f;
}

std::string unitList(const UnitColumn& c) {
  std::string s;
  for (const auto& [u, f] : c.units) s += (s.empty() ? "" : ", ") + (u.empty() ? std::string("(none)") : u);
  return s;
}

// Columns of a CSV with a "name[unit]" header, converted to SI; rows[i] gives each row's line number.
struct CsvData {
  std::vector<std::vector<double>> col;  // in the order of the requested columns
  std::vector<long> lines;
  std::vector<std::string> names;
};

CsvData readUnitCsv(const std::string& file, const std::vector<UnitColumn>& spec) {
  requireInputFile(file);
  std::ifstream in(file);
  if (!in) throw InputError(file, "", 0, "cannot open file");
  CsvData d;
  d.col.resize(spec.size());
  std::vector<int> where(spec.size(), -1);  // field index of each requested column
  std::vector<double> factor(spec.size(), 1.0);
  std::size_t nfields = 0;
  std::string line;
  long ln = 0, header_line = 0;
  while (std::getline(in, line)) {
    ++ln;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const std::vector<std::string> f = splitFields(s);
    if (header_line == 0) {
      header_line = ln;
      nfields = f.size();
      for (std::size_t k = 0; k < f.size(); ++k) {
        const auto lb = f[k].find('[');
        const std::string name = printable(trim(f[k].substr(0, lb)));
        std::string unit;
        if (lb != std::string::npos) {
          const auto rb = f[k].find(']', lb);
          if (rb == std::string::npos || trim(f[k].substr(rb + 1)) != "")
            throw InputError(file, name, ln, "malformed header field '" + printable(f[k]) + "' (expected name[unit])");
          unit = trim(f[k].substr(lb + 1, rb - lb - 1));
        }
        std::size_t c = 0;
        while (c < spec.size() && spec[c].name != name) ++c;
        if (c == spec.size()) throw InputError(file, name, ln, "unknown column");
        if (where[c] >= 0) throw InputError(file, name, ln, "duplicate column");
        if (unit == "-") unit.clear();
        const auto u = spec[c].units.find(unit);
        if (u == spec[c].units.end())
          throw InputError(file, name, ln,
                           (unit.empty() ? std::string("missing unit") : "unknown unit '" + printable(unit) + "'") +
                               " (known: " + unitList(spec[c]) + ")");
        where[c] = static_cast<int>(k);
        factor[c] = u->second;
        d.names.push_back(name);
      }
      for (std::size_t c = 0; c < spec.size(); ++c)
        if (where[c] < 0) throw InputError(file, spec[c].name, ln, "missing column");
      continue;
    }
    if (f.size() != nfields)
      throw InputError(file, "", ln, "expected " + std::to_string(nfields) + " fields, found " + std::to_string(f.size()));
    for (std::size_t c = 0; c < spec.size(); ++c) {
      const std::string& txt = f[static_cast<std::size_t>(where[c])];
      std::string why;
      const std::optional<double> v = parseDecimal(txt, &why);
      if (!v) throw InputError(file, spec[c].name, ln, why);
      if (!withinMagnitude(*v)) throw InputError(file, spec[c].name, ln, std::string("magnitude above ") + kMaxMagnitudeText);
      d.col[c].push_back(*v * factor[c]);
    }
    d.lines.push_back(ln);
  }
  if (header_line == 0) throw InputError(file, "", 0, "no header line");
  if (d.lines.size() < 2) throw InputError(file, "", 0, "needs at least 2 data rows");
  return d;
}

void requireIncreasing(const std::string& file, const CsvData& d, std::size_t c, const std::string& name) {
  const auto& x = d.col[c];
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1]))
      throw InputError(file, name, d.lines[i], "not strictly increasing (previous row " + std::to_string(d.lines[i - 1]) + ")");
}

void requireRange(const std::string& file, const CsvData& d, std::size_t c, const std::string& name, double lo,
                  double hi) {
  for (std::size_t i = 0; i < d.col[c].size(); ++i)
    if (d.col[c][i] < lo || d.col[c][i] > hi)
      throw InputError(file, name, d.lines[i], "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void writeComments(std::ostream& os, const std::vector<std::string>& comments) {
  for (const auto& c : comments) os << "# " << c << '\n';
}

}  // namespace

SyntheticSpec SyntheticWindData::spec(const std::string& envelope) const {
  const auto it = envelopes.find(envelope);
  if (it == envelopes.end()) {
    std::vector<std::string> names;
    for (const auto& [n, t] : envelopes) names.push_back(n);
    throw InputError(file, "envelope." + envelope, 0, "no such envelope (file has: " + join(names) + ")");
  }
  SyntheticSpec s{it->second, buildup, backoff, gust, sample_step};
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "", 0, e.what());
  }
  return s;
}

SyntheticWindData readSyntheticWindFile(const std::string& path) {
  requireInputFile(path);
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, "", static_cast<long>(e.source().begin.line), std::string(e.description()));
  }
  TomlReader r(path);
  r.allowOnly(root, "", {"title", "placeholder", "placeholder_note", "envelope", "shear", "gust", "sampling"});
  SyntheticWindData d;
  d.file = path;
  d.title = r.string(root, "title", "title");
  const toml::node& ph = r.node(root, "placeholder", "placeholder");
  if (!ph.is_boolean()) throw InputError(path, "placeholder", lineOf(ph), "must be true or false");
  d.placeholder = *ph.value<bool>();
  if (d.placeholder) d.placeholder_note = r.string(root, "placeholder_note", "placeholder_note");

  const toml::table& env = r.table(root, "envelope", "envelope");
  for (const auto& [k, n] : env) {
    const std::string name(k.str()), full = "envelope." + name;
    if (!n.is_table()) throw InputError(path, full, lineOf(n), "must be a table");
    const toml::table& t = *n.as_table();
    r.allowOnly(t, full + ".", {"provenance", "altitude_km", "speed_mps"});
    d.provenance[full] = r.provenance(t, full + ".");
    d.envelopes[name] = r.table1D(t, full, r.array(t, "altitude_km", full + ".altitude_km"),
                                  r.array(t, "speed_mps", full + ".speed_mps"), 1000.0);
  }
  if (d.envelopes.empty()) throw InputError(path, "envelope", lineOf(env), "no envelope tables");

  const toml::table& shear = r.table(root, "shear", "shear");
  r.allowOnly(shear, "shear.", {"buildup", "backoff", "thin_layer"});
  const toml::table& thin = r.table(shear, "thin_layer", "shear.thin_layer");
  r.allowOnly(thin, "shear.thin_layer.", {"provenance", "exponent"});
  d.provenance["shear.thin_layer"] = r.provenance(thin, "shear.thin_layer.");
  const double exponent = r.number(thin, "exponent", "shear.thin_layer.exponent");
  d.buildup = readShear(r, shear, "buildup", exponent, d.provenance);
  d.backoff = readShear(r, shear, "backoff", exponent, d.provenance);
  d.gust = readGust(r, root, d.provenance);
  if (const toml::node* s = root.get("sampling")) {
    if (!s->is_table()) throw InputError(path, "sampling", lineOf(*s), "must be a table");
    r.allowOnly(*s->as_table(), "sampling.", {"sample_step_m"});
    d.sample_step = r.number(*s->as_table(), "sample_step_m", "sampling.sample_step_m");
    double span = 0;  // the profile is sampled over the envelopes' altitude range
    for (const auto& [name, t] : d.envelopes) span = std::max(span, t.x().back() - t.x().front());
    if (d.sample_step > 0 && !(span / d.sample_step <= kMaxOutputSamples))
      throw InputError(path, "sampling.sample_step_m", lineOf(*s), "gives " + std::to_string(static_cast<long long>(std::min(span / d.sample_step, 1e18))) +
                                                                 " profile knots (limit " + std::to_string(static_cast<long>(kMaxOutputSamples)) + ")");
  }
  for (const auto& [name, t] : d.envelopes) d.spec(name);  // validates every combination now
  return d;
}

WindProfile readMeasuredWindCsv(const std::string& path) {
  const std::vector<UnitColumn> spec{{"altitude", {{"m", 1.0}, {"km", 1000.0}, {"ft", kFt}}},
                                     {"speed", {{"m/s", 1.0}, {"kt", kKt}, {"ft/s", kFt}}},
                                     {"direction", {{"deg", 1.0}}}};
  CsvData d = readUnitCsv(path, spec);
  requireIncreasing(path, d, 0, "altitude");
  requireRange(path, d, 1, "speed", 0.0, 1e3);
  requireRange(path, d, 2, "direction", 0.0, 360.0);
  try {
    return measuredProfile(d.col[0], d.col[1], d.col[2], std::filesystem::path(path).filename().string());
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", 0, e.what());
  }
}

ReferenceTrajectory readTrajectoryCsv(const std::string& path, Interp interp) {
  const std::vector<UnitColumn> spec{{"t", {{"s", 1.0}}},
                                     {"altitude", {{"m", 1.0}, {"km", 1000.0}, {"ft", kFt}}},
                                     {"V", {{"m/s", 1.0}, {"kt", kKt}, {"ft/s", kFt}}},
                                     {"Mach", {{"", 1.0}}},
                                     {"q", {{"Pa", 1.0}, {"kPa", 1000.0}, {"lbf/ft2", kLbfPerFt2}}},
                                     {"chi_c", {{"rad", 1.0}, {"deg", kDeg}}}};
  CsvData d = readUnitCsv(path, spec);
  requireIncreasing(path, d, 0, "t");
  for (std::size_t c : {2u, 3u, 4u}) requireRange(path, d, c, spec[c].name, 0.0, 1e12);
  try {
    return ReferenceTrajectory::fromColumns(d.col[0], d.col[1], d.col[2], d.col[3], d.col[4], d.col[5], interp);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", 0, e.what());
  }
}

const Names<std::string>& windKindTexts() {
  static const Names<std::string> n = [] {
    Names<std::string> v;
    for (const auto& [name, kind] : windKindNames()) v.emplace_back(name, name);
    return v;
  }();
  return n;
}

WindCase parseWindCase(const toml::table& wind, const std::string& case_file) {
  const TomlSection s(wind, case_file, "wind");
  WindCase c;
  const FieldReader r(s);
  visitWindFields(r, c);
  if (c.kind == "measured" && !std::isfinite(c.azimuth_deg)) s.fail("azimuth_deg", "required for a measured profile");
  if (c.kind != "none" && c.profile_file.empty()) s.string("profile");  // "missing key"
  s.finish();
  return c;
}

WindSpec readWindSpec(const WindCase& c) {
  WindSpec s;
  static_cast<WindPlacement&>(s) = c;
  try {
    s.kind = parseWindKind(c.kind);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "wind.kind", 0, e.what());
  }
  s.source = c.profile_file;
  s.envelope = c.envelope;
  if (s.kind == WindKind::Measured) s.measured = readMeasuredWindCsv(c.profile_file);
  if (s.kind == WindKind::Synthetic || s.kind == WindKind::ReversedShear) {
    const SyntheticWindData data = readSyntheticWindFile(c.profile_file);
    s.synthetic = data.spec(c.envelope);
    s.placeholder = data.placeholder;
  }
  return s;
}

void writeWindProfileCsv(std::ostream& os, const WindProfile& p, const std::vector<std::string>& comments) {
  writeComments(os, comments);
  os << "altitude[m],speed[m/s]" << (p.hasDirection() ? ",direction[deg]" : "") << '\n' << std::setprecision(12);
  for (double h : p.speed.x()) {
    os << h << ',' << p.speedAt(h);
    if (p.hasDirection()) os << ',' << p.directionFromAt(h);
    os << '\n';
  }
}

void writeAlphaWCsv(std::ostream& os, const WindExcitation& w, const Table1D& alpha_w,
                    const std::vector<std::string>& comments) {
  writeComments(os, comments);
  os << "t[s],altitude[m],V[m/s],chi_c[deg],V_w[m/s],alpha_w[rad],alpha_w[deg]\n" << std::setprecision(12);
  const ReferenceTrajectory& tr = w.trajectory();
  for (std::size_t i = 0; i < alpha_w.x().size(); ++i) {
    const double t = alpha_w.x()[i], h = tr.altitude(t), a = alpha_w.y()[i];
    os << t << ',' << h << ',' << tr.V(t) << ',' << tr.chi_c(t) / kDeg << ',' << w.windComponent(h) << ',' << a
       << ',' << a / kDeg << '\n';
  }
}

}  // namespace lvsim
