#pragma once
// What the hybrid driver needs of an adaptive one-step integrator with root finding (CVODE,
// ARKODE): one internal step towards a stop time, dense output within the last step, the roots
// found, re-initialisation for a new segment, per-segment statistics and failures with the worst
// components. The driver (hybrid_driver.cpp) does the rest the same way for every such integrator.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "lvsim/solvers/solver_failure.hpp"
#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

// What the hybrid driver does at the model's known time discontinuities.
enum class BreakpointPolicy { ignore, stop, reinit };
const char* toString(BreakpointPolicy p);

enum class StepReturn { step, tstop, root };

class AdaptiveStepper {
 public:
  virtual ~AdaptiveStepper() = default;
  // New segment at (t, y): the model's current mode and its root set, counters zeroed. The stop
  // time must be set again afterwards.
  virtual void reinit(double t, const Eigen::VectorXd& y) = 0;
  virtual void setStopTime(double tstop) = 0;
  // One internal step; returns the time and state reached. Throws SolverFailure on any error.
  virtual StepReturn step(double tout, double& t, Eigen::VectorXd& y) = 0;
  // max_steps between output times (throws SolverFailure); the counter restarts at each output.
  virtual void checkWork() const = 0;
  virtual void resetWorkCounter() = 0;
  virtual void interpolate(double t, Eigen::VectorXd& y) const = 0;
  virtual std::vector<int> rootsFound() const = 0;  // +1/-1 per witness, 0 none
  virtual long numSteps() const = 0;                 // in this segment
  virtual double currentTime() const = 0;            // the end of the last internal step
  virtual double lastStep() const = 0;
  // This segment's counters (snake_case keys; at least steps, rhs_evals, last_step, last_order).
  virtual StatMap segmentStats() const = 0;
  virtual SolverFailure failure(const std::string& flag, const std::string& detail, double t) const = 0;
};

}  // namespace lvsim
