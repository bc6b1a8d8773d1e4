#pragma once
// Solver statistics as an ordered name -> value map (Cantera's solverStats() shape), summed over
// the integration segments between re-initialisations and kept per segment.
#include <chrono>
#include <ctime>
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

// Wall and CPU time of one integration segment: started at its (re)initialisation, read when its
// statistics are taken. Never read per step (two clock calls per step were 23 % of an integration).
class SegmentClock {
 public:
  SegmentClock() { restart(); }
  void restart() {
    wall0_ = std::chrono::steady_clock::now();
    cpu0_ = std::clock();
  }
  double wallSeconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count(); }
  double cpuSeconds() const { return static_cast<double>(std::clock() - cpu0_) / CLOCKS_PER_SEC; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  std::clock_t cpu0_ = 0;
};

// Keys whose total is the latest value, not a sum (last step size, last order, current time ...).
bool isLastValueStat(const std::string& key);

}  // namespace lvsim
