#include "lvsim/io/case_schema.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "lvsim/io/run_case.hpp"
#include "lvsim/io/units.hpp"
#include "lvsim/io/wind_io.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

Kind kindOfUnit(const char* unit) {  // the units a field list reads as {value, units}
  const std::string u = unit;
  if (u == "rad") return Kind::Angle;
  if (u == "rad/s") return Kind::Frequency;
  throw std::logic_error(std::string("case field list: no quantity kind for unit '") + unit + "'");
}

std::string rangeText(Range r) {
  if (r == Range::positive) return "> 0";
  if (r == Range::nonNegative) return ">= 0";
  if (r == Range::sign) return "1 or -1";
  return "";
}

// ---------------- the docs tables ----------------

// One row per field: | `key` | type | default | meaning |.
class MarkdownTable {
 public:
  void number(const Field& f, double x, Range r) { row(f, join(unitText(f, "number"), rangeText(r)), numberText(x)); }
  void scaled(const Field& f, double x, double unit_si, Range r) {
    row(f, join(f.unit, rangeText(r)), numberText(x / unit_si));
  }
  void quantity(const Field& f, double x) {
    const Kind k = kindOfUnit(f.unit);
    std::string d = numberText(x) + " " + f.unit;
    if (k == Kind::Angle && std::isfinite(x)) d += " (" + formatNumber(x * 180.0 / M_PI, 6) + " deg)";
    row(f, (k == Kind::Angle ? "angle {value, units}: " : "frequency {value, units}: ") + acceptedUnits(k), d);
  }
  template <class I>
  void integer(const Field& f, I x, long lowest, long highest) {
    const std::string range = highest == kIntMax ? ">= " + std::to_string(lowest)
                                                 : "in [" + std::to_string(lowest) + ", " + std::to_string(highest) + "]";
    row(f, "integer " + range, std::to_string(static_cast<long>(x)));
  }
  void flag(const Field& f, bool x) { row(f, "bool", fieldText(x)); }
  template <class E>
  void choice(const Field& f, E x, const Names<E>& names, const char* = nullptr) {
    std::string t;
    for (const auto& [n, e] : names) t += (t.empty() ? "" : " | ") + ("`\"" + std::string(n) + "\"`");
    row(f, t, nameOf(names, x));
  }
  void text(const Field& f, const std::string& x) { row(f, "string", x.empty() ? "none" : "`" + x + "`"); }
  void path(const Field& f, const std::string& x) { row(f, "path", x.empty() ? "none" : x); }
  void numbers(const Field& f, const std::vector<double>& x) {
    row(f, unitText(f, "array", "array (", ")"), fieldText(x));
  }
  void scalarOrArray(const Field& f, double x, const std::vector<double>& array, Range r) {
    row(f, join(unitText(f, "number or array", "number or array (", ")"), rangeText(r)),
        array.empty() ? numberText(x) : fieldText(array));
  }
  const std::string& markdown() const { return md_; }

 private:
  static std::string join(const std::string& a, const std::string& b) { return b.empty() ? a : a + ", " + b; }
  static std::string unitText(const Field& f, const char* none, const std::string& pre = "", const std::string& post = "") {
    return std::string(f.unit) == "1" ? none : pre + f.unit + post;
  }
  static std::string numberText(double x) {
    if (std::isnan(x)) return "none";
    if (std::isinf(x)) return x > 0 ? "never (inf)" : "-inf";
    return fieldText(x);
  }
  static std::string cell(std::string s) {  // a '|' in a cell ends it: escape it
    for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2)
      if (i == 0 || s[i - 1] != '\\') s.insert(i, "\\");
    return s;
  }
  void row(const Field& f, const std::string& type, const std::string& value) {
    const std::string d = f.required ? "required" : f.default_text ? f.default_text : value;
    md_ += "| `" + std::string(f.key) + "` | " + cell(type) + " | " + cell(d) + " | " + cell(f.doc) + " |\n";
  }
  std::string md_ = "| key | type | default | meaning |\n|---|---|---|---|\n";
};

template <class Visit>
KeyTable table(std::string id, Visit visit) {
  MarkdownTable m;
  visit(m);
  return {std::move(id), m.markdown()};
}

}  // namespace

std::string fieldText(double v) {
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

std::string fieldText(bool b) { return b ? "true" : "false"; }

std::string fieldText(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fieldText(v[i]);
  return s + "]";
}

// ---------------- FieldReader ----------------

void FieldReader::number(const Field& f, double& x, Range r) const {
  if (!given(f)) {
    if (r == Range::nonNegative && x < 0) s_.fail(f.key, "must be >= 0");
    return;
  }
  x = s_.number(f.key);
  if (r == Range::positive && !(x > 0)) s_.fail(f.key, "must be > 0");
  if (r == Range::nonNegative && x < 0) s_.fail(f.key, "must be >= 0");
  if (r == Range::sign && x != 1.0 && x != -1.0) s_.fail(f.key, "must be 1 or -1");
}

void FieldReader::scaled(const Field& f, double& x, double unit_si, Range r) const {
  if (!given(f)) return;
  double v = x / unit_si;
  number(f, v, r);
  x = v * unit_si;
}

void FieldReader::quantity(const Field& f, double& x) const {
  if (given(f)) x = s_.quantity(f.key, kindOfUnit(f.unit));
}

void FieldReader::flag(const Field& f, bool& x) const {
  if (given(f)) x = s_.boolean(f.key);
}

void FieldReader::text(const Field& f, std::string& x) const {
  if (given(f)) x = s_.string(f.key);
}

void FieldReader::path(const Field& f, std::string& x) const {
  if (!given(f)) return;
  const std::filesystem::path p = s_.string(f.key);
  x = (p.is_absolute() ? p : std::filesystem::path(s_.file()).parent_path() / p).string();
}

void FieldReader::numbers(const Field& f, std::vector<double>& x) const {
  if (given(f)) x = s_.numbers(f.key);
}

void FieldReader::scalarOrArray(const Field& f, double& x, std::vector<double>& array, Range r) const {
  if (!s_.isArray(f.key)) return number(f, x, r);
  array = s_.numbers(f.key);
  if (array.empty()) s_.fail(f.key, "empty array");
  for (double a : array)
    if ((r == Range::positive && !(a > 0)) || (r == Range::nonNegative && !(a >= 0)))
      s_.fail(f.key, "every entry must be " + rangeText(r));
}

// ---------------- FieldOverride ----------------

void FieldOverride::number(const Field& f, double& x, Range r) {
  if (key_ != f.key) return;
  found_ = true;
  std::string why;  // the message below says what is wrong for every kind of bad text
  const std::optional<double> v = parseDecimal(value_, &why);
  const bool ok = v && withinMagnitude(*v) && (r != Range::positive || *v > 0) && (r != Range::nonNegative || *v >= 0) &&
                  (r != Range::sign || *v == 1.0 || *v == -1.0);
  if (!ok) fail("must be finite" + (rangeText(r).empty() ? "" : " and " + rangeText(r)) + ", got " + value_);
  x = *v;
}

void FieldOverride::text(const Field& f, std::string& x) {
  if (key_ != f.key) return;
  found_ = true;
  x = value_;
}

// ---------------- the tables ----------------

std::vector<KeyTable> caseKeyTables() {
  RunCase c;  // every default
  GainForm form = GainForm::steps;
  StepGains steps;
  GainScheduleParams b4;
  bool clamp = false;
  return {
      table("top", [&](auto& m) { visitCaseTopFields(m, c); }),
      table("control", [&](auto& m) { visitControlFields(m, c.control); }),
      table("control.filters", [&](auto& m) { visitFilterFields(m, c.control.filters); }),
      table("control.gains", [&](auto& m) { visitGainFormField(m, form); }),
      table("control.gains.steps", [&](auto& m) { visitStepGainFields(m, steps); }),
      table("control.gains.B.4", [&](auto& m) { visitB4Fields(m, b4); }),
      table("stop", [&](auto& m) { visitStopFields(m, c.stop), visitStopRuleField(m, clamp); }),
      table("aero", [&](auto& m) { visitAeroSection(m, c); }),
      table("wind", [&](auto& m) { visitWindFields(m, c.wind); }),
      table("solver", [&](auto& m) { visitSolverKindField(m, c), visitSolverCommonFields(m, c); }),
      table("solver.cvode", [&](auto& m) { visitCvodeFields(m, c.cvode); }),
      table("solver.arkode", [&](auto& m) { visitArkodeFields(m, c.arkode); }),
      table("solver.rkg", [&](auto& m) { visitRkgFields(m, c); }),
      table("output", [&](auto& m) { visitOutputFields(m, c); }),
  };
}

std::string keyTableBegin(const std::string& id) {
  return "<!-- case-keys " + id + ": generated from the field lists by scripts/update_case_docs.py, do not edit -->";
}

}  // namespace lvsim
