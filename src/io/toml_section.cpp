#include "lvsim/io/toml_section.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "lvsim/io/input_limits.hpp"
#include "lvsim/io/number.hpp"

namespace lvsim {

namespace {

// A TOML number within the magnitude every physical input stays below (kMaxMagnitude).
std::optional<double> boundedNumber(const toml::node& n, std::string& why) {
  const std::optional<double> v = tomlNumber(n);
  if (!v) {
    why = n.is_number() ? "not a finite number" : "expected a number";
    return std::nullopt;
  }
  if (!withinMagnitude(*v)) {
    why = "magnitude above " + std::string(kMaxMagnitudeText) + " (no physical input is this large)";
    return std::nullopt;
  }
  return v;
}

std::string_view trimCell(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string_view::npos ? std::string_view() : s.substr(b, e - b + 1);
}

// The cells of a CSV line: split at every comma (n commas, n + 1 cells), each trimmed.
template <class F>  // f(index, cell)
std::size_t forEachCell(std::string_view line, F f) {
  std::size_t i = 0;
  for (std::size_t from = 0;; ++i) {
    const std::size_t comma = line.find(',', from);
    f(i, trimCell(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from)));
    if (comma == std::string_view::npos) return i + 1;
    from = comma + 1;
  }
}

std::string readWholeFile(const std::string& file, const std::string& column) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, column, 0, "cannot open CSV file");
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

}  // namespace

toml::table parseTomlFile(const std::string& file) {
  requireInputFile(file);
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, "", static_cast<long>(e.source().begin.line), std::string(e.description()));
  }
}

// One pass over the file's text with views into it: the vehicle's tables read a column each from
// the same 330 kB file, and a copy of every cell per line per column was most of `lvsim data`.
std::vector<double> readCsvColumn(const std::string& file, const std::string& column) {
  requireInputFile(file, column);
  const std::string text = readWholeFile(file, column);
  long lineNo = 0, col = -1;
  std::size_t nfields = 0;
  std::vector<double> out;
  for (std::size_t from = 0; from < text.size();) {
    const std::size_t end = std::min(text.find('\n', from), text.size());
    const std::string_view line(text.data() + from, end - from);
    from = end + 1;
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    if (col < 0) {
      nfields = forEachCell(line, [&](std::size_t i, std::string_view cell) {
        if (cell == column) col = static_cast<long>(i);
      });
      if (col < 0) throw InputError(file, column, lineNo, "no such column in the header");
      continue;
    }
    std::string_view cell;
    const std::size_t n = forEachCell(line, [&](std::size_t i, std::string_view c) {
      if (static_cast<long>(i) == col) cell = c;
    });
    if (n != nfields)  // ragged rows would shift columns silently
      throw InputError(file, column, lineNo, "expected " + std::to_string(nfields) + " fields (as the header), found " +
                                                 std::to_string(n));
    std::string why;
    const std::optional<double> v = parseDecimal(cell, &why);
    if (!v) throw InputError(file, column, lineNo, why);
    if (!withinMagnitude(*v))
      throw InputError(file, column, lineNo, "magnitude above " + std::string(kMaxMagnitudeText));
    out.push_back(*v);
  }
  if (col < 0) throw InputError(file, column, lineNo, "no header line");
  return out;
}

TomlSection::TomlSection(const toml::table& table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

void TomlSection::fail(const std::string& key, const std::string& what) const {
  const toml::node* n = table_.get(key);
  const long ln = n ? line(*n) : static_cast<long>(table_.source().begin.line);
  throw InputError(file_, keyPath(key), ln, what);
}

bool TomlSection::has(const std::string& key) const { return table_.contains(key); }

bool TomlSection::isTable(const std::string& key) const {
  const toml::node* n = table_.get(key);
  return n && n->is_table();
}

bool TomlSection::isArray(const std::string& key) const {
  const toml::node* n = table_.get(key);
  return n && n->is_array();
}

const toml::node& TomlSection::node(const std::string& key) const {
  const toml::node* n = table_.get(key);
  if (!n) fail(key, "missing key");
  used_.insert(key);
  return *n;
}

std::string TomlSection::string(const std::string& key) const {
  const auto v = node(key).value<std::string>();
  if (!v) fail(key, "expected a string");
  return *v;
}

std::string TomlSection::stringOr(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

long TomlSection::integer(const std::string& key, long lo, long hi) const {
  const toml::node& n = node(key);
  if (!n.is_integer()) fail(key, "expected an integer");
  const std::optional<std::int64_t> v = tomlInteger(n, lo, hi);
  if (!v) fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<long>(*v);
}

bool TomlSection::boolean(const std::string& key) const {
  const toml::node& n = node(key);
  if (!n.is_boolean()) fail(key, "expected true or false");
  return *n.value<bool>();
}

double TomlSection::toNumber(const toml::node& n, const std::string& key) const {
  std::string why;
  const std::optional<double> v = boundedNumber(n, why);
  if (!v) throw InputError(file_, keyPath(key), line(n), why);
  return *v;
}

double TomlSection::number(const std::string& key) const { return toNumber(node(key), key); }

std::vector<double> TomlSection::numbers(const std::string& key) const {
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of numbers");
  std::vector<double> out;
  for (const toml::node& n : *a) out.push_back(toNumber(n, key));
  return out;
}

std::vector<std::string> TomlSection::strings(const std::string& key) const {
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const toml::node& n : *a) {
    if (!n.is_string()) throw InputError(file_, keyPath(key), line(n), "expected a string");
    out.push_back(*n.value<std::string>());
  }
  return out;
}

std::vector<std::vector<double>> TomlSection::matrix(const std::string& key) const {
  const toml::array* a = node(key).as_array();
  if (!a) fail(key, "expected an array of arrays of numbers");
  std::vector<std::vector<double>> out;
  for (const toml::node& row : *a) {
    const toml::array* r = row.as_array();
    if (!r) throw InputError(file_, keyPath(key), line(row), "expected an array of numbers");
    std::vector<double> v;
    for (const toml::node& n : *r) v.push_back(toNumber(n, key));
    out.push_back(std::move(v));
  }
  return out;
}

TomlSection TomlSection::section(const std::string& key) const {
  const toml::table* t = node(key).as_table();
  if (!t) fail(key, "expected a table");
  return TomlSection(*t, file_, keyPath(key));
}

std::vector<TomlSection> TomlSection::sections(const std::string& key) const {
  const toml::array* a = node(key).as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "expected an array of tables ([[" + key + "]])");
  std::vector<TomlSection> out;
  int i = 0;
  for (const toml::node& n : *a)
    out.emplace_back(*n.as_table(), file_, keyPath(key) + "[" + std::to_string(++i) + "]");
  return out;
}

double TomlSection::convert(const TomlSection& s, const std::string& key, Kind kind) const {
  const std::string u = s.string("units");
  const auto f = siFactor(kind, u);
  if (!f) s.fail("units", "unit '" + u + "' not accepted for " + keyPath(key) + " (accepted: " +
                            acceptedUnits(kind) + ")");
  return *f;
}

double TomlSection::quantity(const std::string& key, Kind kind) const {
  const TomlSection s = section(key);
  const double v = s.number("value") * convert(s, key, kind);
  if (s.has("provenance")) s.provenance();
  s.finish();
  return v;
}

Provenance TomlSection::provenance(const std::string& key) const {
  const TomlSection s = section(key);
  Provenance p{s.string("source"), s.string("grade")};
  static const std::set<std::string> grades{"P", "P-fig", "S", "D", "E", "R"};
  if (!grades.count(p.grade)) s.fail("grade", "unknown grade '" + p.grade + "' (P, P-fig, S, D, E, R)");
  s.finish();
  return p;
}

TimeTable TomlSection::timeTable(const std::string& key, Kind kind) const {
  const TomlSection s = section(key);
  const double f = convert(s, key, kind);
  std::vector<double> t, v;
  if (s.has("file")) {
    const std::filesystem::path csv =
        std::filesystem::path(file_).parent_path() / s.string("file");
    try {
      t = readCsvColumn(csv.string(), s.string("time_column"));
      v = readCsvColumn(csv.string(), s.string("column"));
    } catch (const InputError& e) {
      s.fail("file", e.what());  // name the TOML key as well as the CSV location
    }
  } else {
    t = s.numbers("t");
    v = s.numbers("value");
  }
  if (t.size() != v.size())
    s.fail("value", "t and value differ in length (" + std::to_string(t.size()) + " vs " +
                        std::to_string(v.size()) + ")");
  if (t.empty()) s.fail("t", "empty table");
  if (long i = firstNonIncreasing(t); i >= 0)
    s.fail("t", "times not strictly increasing at entry " + std::to_string(i + 1));
  for (double& x : v) x *= f;
  TimeTable tt;
  try {
    tt = TimeTable{Table1D(std::move(t), std::move(v)), s.provenance()};
  } catch (const std::invalid_argument& e) {
    s.fail("value", e.what());
  }
  s.finish();
  return tt;
}

void TomlSection::finish() const {
  for (const auto& [k, n] : table_) {
    const std::string key(k.str());
    if (!used_.count(key)) throw InputError(file_, keyPath(key), line(n), "unknown key");
  }
}

}  // namespace lvsim
