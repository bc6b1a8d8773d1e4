#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

bool isLastValueStat(const std::string& key) {
  return key.rfind("last_", 0) == 0 || key.rfind("current_", 0) == 0 || key == "t_start" || key == "dt" ||
         key == "t_end" || key == "initial_step";
}

void SolverStats::addSegment(const StatMap& seg) {
  segments.push_back(seg);
  for (const auto& [k, v] : seg) {
    if (isLastValueStat(k)) {
      if (k == "t_start" || k == "initial_step") {
        if (!total.count(k)) total[k] = v;  // the first segment's
      } else {
        total[k] = v;
      }
    } else {
      total[k] += v;
    }
  }
}

}  // namespace lvsim
