#pragma once
#include <string>

namespace lvsim {

// Where a number comes from: a source and a grade (saturn-v-as506-data.md §0): P, P-fig, S, D,
// E, R or GAP. E, R and GAP values are placeholders, flagged wherever they are used.
struct Provenance {
  std::string source, grade;
  bool placeholder() const { return grade == "E" || grade == "R" || grade == "GAP"; }
};

}  // namespace lvsim
