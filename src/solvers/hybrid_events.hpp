#pragma once
// The one event core every integrator shares (CVODE and ARKODE through the hybrid driver, RKG
// through its step loop): a located witness crossing -> the model's reset (handleWitness), the
// mode-exit re-check chain after it (checkModeExit, bounded per instant), and the chattering guard
// over a sliding time window. The integrators only locate crossings, each its own way.
#include <Eigen/Dense>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/solvers/solver_failure.hpp"

namespace lvsim {

// Chattering guard: more than chatter_max_events state events within chatter_window seconds, or
// more than max_switches_per_instant mode-exit switches at one time, is a failure ("chattering").
struct EventGuard {
  int max_switches_per_instant = 8;
  int chatter_max_events = 20;
  double chatter_window = 1e-3;
};

// Throws std::invalid_argument naming the bad field.
void validateGuard(const EventGuard& g);

// The failure an integrator reports at t (it adds its worst components).
using FailureFn = std::function<SolverFailure(double t, const std::string& flag, const std::string& detail)>;

class EventCore {
 public:
  EventCore(HybridOde& model, EventGuard guard, FailureFn fail);

  // Witness `witness` crossed at t in `direction`: applies the model's reset to y and returns the
  // event with its generic fields filled, or nothing if the crossing causes no event.
  std::optional<EventRecord> fire(double t, Eigen::VectorXd& y, int witness, int direction);
  // The mode-exit re-check after a switch (SciML #3222): chained switches at t until the mode
  // settles. Throws the "chattering" failure beyond max_switches_per_instant.
  std::vector<EventRecord> settle(double t, Eigen::VectorXd& y);
  // fire, then settle: every event of one crossing, in order (empty: no event).
  std::vector<EventRecord> crossing(double t, Eigen::VectorXd& y, int witness, int direction);
  // Counts an event in the sliding window (breakpoints do not count); throws "chattering".
  void count(const EventRecord& ev);

 private:
  HybridOde& model_;
  EventGuard guard_;
  FailureFn fail_;
  std::deque<double> recent_;
};

}  // namespace lvsim
