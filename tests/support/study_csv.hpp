#pragma once
// Convergence tables of the study tests: printed always, and written as CSV into the directory
// named by LVSIM_STUDY_CSV (if set) for validation/plot_stop_rules.py.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lvsim::test {

struct StudyTable {
  std::string name;                  // file stem
  std::vector<std::string> columns;  // header
  std::vector<std::vector<double>> rows;

  void add(std::vector<double> row) { rows.push_back(std::move(row)); }

  void print() const {
    std::printf("%s\n", name.c_str());
    for (const std::string& c : columns) std::printf("%-18s", c.c_str());
    std::printf("\n");
    for (const auto& r : rows) {
      for (double v : r) std::printf("%-18.6g", v);
      std::printf("\n");
    }
  }

  // Writes $LVSIM_STUDY_CSV/<name>.csv; does nothing if the variable is unset.
  void writeIfRequested() const {
    const char* dir = std::getenv("LVSIM_STUDY_CSV");
    if (!dir || !*dir) return;
    const std::string path = std::string(dir) + "/" + name + ".csv";
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
    out << "\n";
    out.precision(17);
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
      out << "\n";
    }
  }
};

}  // namespace lvsim::test
