#pragma once
// The case file's schema in io: the visitors that run the field lists (sim/case_fields.hpp) over a
// TOML section (FieldReader), into /config attributes (AttributeWriter), from a command-line
// override (FieldOverride) and into the key tables of docs/case-format.md (caseKeyTables, printed by
// `lvsim case-keys`); and the lists of the sections that name files (top level, [aero]; [wind] is
// in io/wind_io.hpp).
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/number.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/sim/case_fields.hpp"

namespace lvsim {

// Shortest round-trip text of a number (15 digits, 17 where 15 do not round-trip), as /config
// records settings; "[a, b]" for an array.
std::string fieldText(double v);
std::string fieldText(bool b);
std::string fieldText(const std::vector<double>& v);

// The named choice of `key` in s (fallback when absent); an unknown name is an error listing the
// names: "unknown NOUN 'x' (a, b)".
template <class E>
E pickName(const TomlSection& s, const std::string& key, const Names<E>& names, E fallback, const char* noun = "value") {
  if (!s.has(key)) return fallback;
  const std::string v = s.string(key);
  std::string list;
  for (const auto& [n, e] : names) {
    if (v == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  s.fail(key, "unknown " + std::string(noun) + " '" + v + "' (" + list + ")");
}

// Reads the listed fields of one section; an absent key keeps the struct's default (a required one
// is "missing key"). Each key read is marked, so the section's finish() rejects every key no list
// names. A path is resolved against the case file's directory; whether it must exist is the
// caller's (a wind profile is checked only when the wind is not calm).
class FieldReader {
 public:
  explicit FieldReader(const TomlSection& s) : s_(s) {}
  void number(const Field& f, double& x, Range r) const;
  void scaled(const Field& f, double& x, double unit_si, Range r) const;
  void quantity(const Field& f, double& x) const;
  template <class I>
  void integer(const Field& f, I& x, long lowest, long highest) const {
    if (given(f)) x = static_cast<I>(s_.integer(f.key, lowest, highest));
  }
  void flag(const Field& f, bool& x) const;
  template <class E>
  void choice(const Field& f, E& x, const Names<E>& names, const char* noun = "value") const {
    if (f.required) s_.string(f.key);  // "missing key"
    x = pickName(s_, f.key, names, x, noun);
  }
  void text(const Field& f, std::string& x) const;
  void path(const Field& f, std::string& x) const;
  void numbers(const Field& f, std::vector<double>& x) const;
  void scalarOrArray(const Field& f, double& x, std::vector<double>& array, Range r) const;

 private:
  bool given(const Field& f) const { return f.required || s_.has(f.key); }
  const TomlSection& s_;
};

// Writes the listed fields as /config attributes "PREFIX.key" -> text.
class AttributeWriter {
 public:
  AttributeWriter(std::map<std::string, std::string>& a, std::string prefix) : a_(a), prefix_(std::move(prefix)) {}
  void number(const Field& f, double x, Range) { put(f, fieldText(x)); }
  void scaled(const Field& f, double x, double unit_si, Range) { put(f, fieldText(x / unit_si)); }
  void quantity(const Field& f, double x) { put(f, fieldText(x)); }
  template <class I>
  void integer(const Field& f, I x, long, long) { put(f, std::to_string(static_cast<long>(x))); }
  void flag(const Field& f, bool x) { put(f, fieldText(x)); }
  template <class E>
  void choice(const Field& f, E x, const Names<E>& names, const char* = nullptr) { put(f, nameOf(names, x)); }
  void text(const Field& f, const std::string& x) { put(f, x); }
  void path(const Field& f, const std::string& x) { put(f, x); }
  void numbers(const Field& f, const std::vector<double>& x) { put(f, fieldText(x)); }
  void scalarOrArray(const Field& f, double x, const std::vector<double>& array, Range) {
    put(f, array.empty() ? fieldText(x) : fieldText(array));
  }

 private:
  void put(const Field& f, std::string v) { a_[prefix_ + f.key] = std::move(v); }
  std::map<std::string, std::string>& a_;
  std::string prefix_;
};

// Sets the one listed field named `key` from command-line text (an override), with the field's own
// kind and range; errors name the option. Only numbers, choices and text can be overridden.
class FieldOverride {
 public:
  FieldOverride(std::string key, std::string value, std::string option)
      : key_(std::move(key)), value_(std::move(value)), option_(std::move(option)) {}
  void number(const Field& f, double& x, Range r);
  template <class E>
  void choice(const Field& f, E& x, const Names<E>& names, const char* = nullptr) {
    if (key_ != f.key) return;
    found_ = true;
    for (const auto& [n, e] : names)
      if (value_ == n) {
        x = e;
        return;
      }
    fail("unknown value '" + value_ + "'");
  }
  void text(const Field& f, std::string& x);
  template <class... Rest>
  void scaled(const Field&, Rest&&...) {}
  template <class... Rest>
  void quantity(const Field&, Rest&&...) {}
  template <class... Rest>
  void integer(const Field&, Rest&&...) {}
  template <class... Rest>
  void flag(const Field&, Rest&&...) {}
  template <class... Rest>
  void path(const Field&, Rest&&...) {}
  template <class... Rest>
  void numbers(const Field&, Rest&&...) {}
  template <class... Rest>
  void scalarOrArray(const Field&, Rest&&...) {}
  bool found() const { return found_; }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError("", option_, 0, what); }
  std::string key_, value_, option_;
  bool found_ = false;
};

// The top level of a case file: the vehicle file and the simulation settings' top-level keys.
template <class V, class Case>  // Case: RunCase, const or not
void visitCaseTopFields(V& v, Case& c) {
  v.path({"vehicle", "1", "vehicle TOML (docs/vehicle-format.md); must exist", true}, c.vehicle);
  visitTopFields(v, c);
}

// [aero]: the model's settings and the C_N/x_cp table file.
template <class V, class Case>
void visitAeroSection(V& v, Case& c) {
  visitAeroFields(v, c.aero);
  v.path({"table", "1", "C_N(t, alpha), x_cp(t, alpha) CSV (below); required if nonlinear, loaded whenever given", false,
          "none"},
         c.aero_table);
}

// One markdown key table of docs/case-format.md per section list: `id` names the table (the
// section, "solver.cvode", "control.gains.steps", ...), `markdown` is the table generated from the
// list with the struct defaults: | key | type | default | meaning |, one line each.
struct KeyTable {
  std::string id, markdown;
};
std::vector<KeyTable> caseKeyTables();

// The docs' marker lines around a generated table (scripts/update_case_docs.py rewrites between
// them; tests/io/test_run_case.cpp checks they hold caseKeyTables() exactly).
std::string keyTableBegin(const std::string& id);
inline constexpr const char* kKeyTableEnd = "<!-- end case-keys -->";

}  // namespace lvsim
