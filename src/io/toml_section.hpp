#pragma once
// Reading one TOML table with unit conversion, provenance and exact error locations. Every key
// read is marked; finish() rejects the keys nobody asked for (unknown keys are errors).
#include <limits>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/units.hpp"
#include "lvsim/model/vehicle.hpp"

namespace lvsim {

class TomlSection {
 public:
  TomlSection(const toml::table& table, std::string file, std::string path);

  bool has(const std::string& key) const;
  bool isTable(const std::string& key) const;
  bool isArray(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;
  // An integer in [lo, hi] (never truncated: 4294967300 is an error where an int is meant).
  long integer(const std::string& key, long lo = std::numeric_limits<int>::min(),
               long hi = std::numeric_limits<int>::max()) const;
  bool boolean(const std::string& key) const;                     // true | false
  double number(const std::string& key) const;                    // a bare number
  double quantity(const std::string& key, Kind kind) const;       // {value, units}
  std::vector<double> numbers(const std::string& key) const;      // array of numbers
  std::vector<std::string> strings(const std::string& key) const; // array of strings
  std::vector<std::vector<double>> matrix(const std::string& key) const;  // array of arrays
  TimeTable timeTable(const std::string& key, Kind kind) const;   // inline or from CSV
  Provenance provenance(const std::string& key = "provenance") const;
  TomlSection section(const std::string& key) const;
  std::vector<TomlSection> sections(const std::string& key) const;  // array of tables

  // Throws on the first key that was never read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const toml::node& node(const std::string& key) const;  // required
  long line(const toml::node& n) const { return static_cast<long>(n.source().begin.line); }
  double toNumber(const toml::node& n, const std::string& key) const;
  double convert(const TomlSection& s, const std::string& key, Kind kind) const;

  const toml::table& table_;
  std::string file_, path_;
  mutable std::set<std::string> used_;
};

// Parses a TOML file; syntax errors become InputError with the line.
toml::table parseTomlFile(const std::string& file);

// Reads one numeric column of a CSV (comment lines '#', a header line of names) into vectors.
std::vector<double> readCsvColumn(const std::string& file, const std::string& column);

}  // namespace lvsim
