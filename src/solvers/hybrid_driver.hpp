#pragma once
// Drives a HybridOde from t0 to t_final with an adaptive integrator (CVODE, ARKODE): output grid,
// per-mode witness roots with reset + ReInit + immediate mode-exit re-check (the shared event core,
// hybrid_events.hpp), breakpoints (ignore | stop | reinit), a chattering guard, and per-segment
// statistics. Output goes through an Observer (odeint style), which every integrator path (CVODE,
// ARKODE, RKG) feeds in the same way, and every path returns a HybridResult.
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/solvers/adaptive_stepper.hpp"
#include "lvsim/solvers/cvode_integrator.hpp"
#include "lvsim/solvers/hybrid_events.hpp"
#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

// One accepted internal step. Counters are cumulative over the run (all segments so far).
struct StepInfo {
  double t = 0;  // end of the step (may lie beyond a root that then cut the segment)
  double h = 0;  // size of the step
  int order = 0;
  int mode = 0;
  int segment = 0;  // index into SolverStats::segments
  long steps = 0, rhs_evals = 0, rhs_evals_ls = 0, jac_evals = 0, err_test_fails = 0,
       nonlin_conv_fails = 0;
};

struct Observer {
  virtual ~Observer() = default;
  // Output grid points, t0 and t_final, optional internal steps, and at each event a sample just
  // before (old mode) and just after (new mode) at the same t, both with is_event_sample = true.
  virtual void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) = 0;
  virtual void step(const StepInfo&) {}
  virtual void event(const EventRecord&) {}
};

struct DriverOptions {
  double t0 = 0, t_final = 1;
  double dt_out = 0;          // output grid t0 + k dt_out (<= 0: t0 and t_final only)
  bool sample_steps = false;  // also sample at the end of every accepted internal step
  // Chattering guard: more than chatter_max_events state events within chatter_window seconds,
  // or more than max_switches_per_instant mode-exit switches at one time, is a failure.
  int chatter_max_events = 20;
  double chatter_window = 1e-3;
  int max_switches_per_instant = 8;
};

EventGuard guardOf(const DriverOptions& d);
// Throws std::invalid_argument naming the bad option.
void validateDriver(const DriverOptions& d);

enum class RunStatus { ok, failed };

struct HybridResult {
  RunStatus status = RunStatus::ok;
  std::string message;                  // empty if ok, else the failure's one-line message
  std::optional<SolverFailure> failure;  // set if failed
  SolverStats stats;                    // total + one map per segment (also on failure)
  std::vector<EventRecord> events;      // state events, mode exits and breakpoints, in time order
  double t_end = 0;                     // time reached
  Eigen::VectorXd y_end;                // state at t_end (the last state CVODE returned)
  int mode_end = 0;
};

// Integrates the model (in its current mode) from y0. Solver failures are returned, not thrown,
// with everything computed so far; invalid options throw std::invalid_argument.
HybridResult runHybridCvode(HybridOde& model, const Eigen::VectorXd& y0, const CvodeOptions& opt,
                            const DriverOptions& drv, Observer* observer = nullptr);

// The same driver over any adaptive stepper, created by `make` at (t0, y0) in the model's mode.
using StepperFactory = std::function<std::unique_ptr<AdaptiveStepper>(double t0, const Eigen::VectorXd& y0)>;
HybridResult runHybrid(HybridOde& model, const Eigen::VectorXd& y0, const StepperFactory& make,
                       BreakpointPolicy breakpoints, const DriverOptions& drv, Observer* observer = nullptr);

}  // namespace lvsim
