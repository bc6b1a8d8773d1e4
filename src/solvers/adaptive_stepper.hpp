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

// The counters a per-step report needs (StepInfo), read without a map, a clock or an allocation.
struct StepCounters {
  long steps = 0, rhs_evals = 0, rhs_evals_ls = 0, jac_evals = 0, err_test_fails = 0, nonlin_conv_fails = 0;
  int order = 0;
  double h = 0;  // last step size
  StepCounters& operator+=(const StepCounters& o) {  // the counts add; order and h are the latest
    steps += o.steps, rhs_evals += o.rhs_evals, rhs_evals_ls += o.rhs_evals_ls, jac_evals += o.jac_evals;
    err_test_fails += o.err_test_fails, nonlin_conv_fails += o.nonlin_conv_fails;
    order = o.order, h = o.h;
    return *this;
  }
};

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
  // This segment's counters (snake_case keys; at least steps, rhs_evals, last_step, last_order),
  // and its wall and CPU time from the (re)initialisation to this call (the clocks are read per
  // segment, never per step: the time includes the driver's and the observer's work).
  virtual StatMap segmentStats() const = 0;
  // The same counters of this segment as segmentStats, for the report at every step. The default
  // reads them from segmentStats() (a map per step, as before); CVODE and ARKODE override it with
  // a read of their counters that allocates nothing.
  virtual StepCounters stepCounters() const {
    const StatMap m = segmentStats();
    auto v = [&m](const char* key) {
      const auto it = m.find(key);
      return it == m.end() ? 0.0 : it->second;
    };
    StepCounters c;
    c.steps = static_cast<long>(v("steps"));
    c.rhs_evals = static_cast<long>(v("rhs_evals"));
    c.rhs_evals_ls = static_cast<long>(v("rhs_evals_ls"));
    c.jac_evals = static_cast<long>(v("jac_evals"));
    c.err_test_fails = static_cast<long>(v("err_test_fails"));
    c.nonlin_conv_fails = static_cast<long>(v("nonlin_conv_fails"));
    c.order = static_cast<int>(v("last_order"));
    c.h = v("last_step");
    return c;
  }
  virtual SolverFailure failure(const std::string& flag, const std::string& detail, double t) const = 0;
};

}  // namespace lvsim
