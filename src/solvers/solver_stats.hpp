#pragma once
// Solver statistics as an ordered name -> value map (Cantera's solverStats() shape), summed over
// the integration segments between re-initialisations and kept per segment.
#include <map>
#include <string>
#include <vector>

namespace lvsim {

using StatMap = std::map<std::string, double>;

struct SolverStats {
  StatMap total;                 // summed over segments (orders and step sizes: last segment's)
  std::vector<StatMap> segments; // one map per ReInit segment, in time order

  // Appends a segment; counters add into total, keys listed in lastValueKeys overwrite.
  void addSegment(const StatMap& seg);
};

// Keys whose total is the latest value, not a sum (last step size, last order, current time ...).
bool isLastValueStat(const std::string& key);

}  // namespace lvsim
