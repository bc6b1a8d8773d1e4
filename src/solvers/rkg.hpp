#pragma once
// Fixed-step Runge-Kutta-Gill (the 1967 program's integrator) over a HybridOde, with three rules
// for the gimbal stop at step boundaries (equations-notes §5, integrator-notes §2.6 item 7).
// See docs/rkg.md for the coefficients, the two forms and the rules.
#include <Eigen/Dense>
#include <functional>
#include <string>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/model/stop_rule.hpp"  // the rule at step boundaries: held, located or clamp1967
#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/hybrid_events.hpp"
#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

// gill: Gill's register-saving form with his round-off compensation ("the" RKG).
// butcher: the same method as a plain Butcher tableau (comparison only).
enum class RkgForm { gill, butcher };

std::string toString(RkgForm form);

// y' = f(t, y) on raw arrays (HybridOde::rhs's signature).
using RkgRhs = std::function<void(double t, const double* y, double* ydot)>;

// One fixed step of Gill's fourth-order method. The gill form keeps its q register from step to
// step (that is the round-off compensation): call resetRegister() whenever y is changed from
// outside (resets, clamps).
class RkgStepper {
 public:
  explicit RkgStepper(int n, RkgForm form = RkgForm::gill);

  // Advances y from t to t + h with four RHS evaluations. If end_on_breakpoint, the last stage is
  // evaluated just below t + h, so a model that is right-continuous in t sees its left limit.
  void step(const RkgRhs& f, double t, double h, Eigen::VectorXd& y, bool end_on_breakpoint = false);

  void resetRegister() { q_.setZero(); }
  const Eigen::VectorXd& registerQ() const { return q_; }
  void setRegisterQ(const Eigen::VectorXd& q);
  RkgForm form() const { return form_; }
  long rhsEvals() const { return rhs_evals_; }

 private:
  void stepGill(const RkgRhs& f, double t, double h, Eigen::VectorXd& y, double t_last);
  void stepButcher(const RkgRhs& f, double t, double h, Eigen::VectorXd& y, double t_last);

  RkgForm form_;
  long rhs_evals_ = 0;
  Eigen::VectorXd q_, k_;          // gill: Gill's register and the stage increment h f
  Eigen::VectorXd k1_, k2_, k3_, yt_;  // butcher: stage slopes and the stage state
};

struct RkgOptions {
  double dt = 0;              // fixed step [s]; steps land on t0 + n dt
  double t_end = 0;           // [s]
  StopRule rule = StopRule::held;
  RkgForm form = RkgForm::gill;
  int output_every = 1;       // a sample every n grid steps (t0 and t_end always) ...
  double output_dt = 0;       // ... or, if > 0, every output_dt, which must be a multiple of dt
  EventGuard guard;           // chattering guard (the event core shared with CVODE and ARKODE)
  double locate_rtol = 1e-12;  // located: event time to this fraction of the step
  int locate_max_iter = 200;
};

using RkgSampleFn =
    std::function<void(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample)>;
using RkgEventFn = std::function<void(const EventRecord&)>;

// Integrates model from (t0, y) to opt.t_end; y holds the final state on return. Samples: t0, the
// output grid, t_end, and at each event the states just before and after (is_event_sample); a
// grid sample at an event time follows its event samples and carries the post-event state.
// Returns stats: steps, rhs_evals, dt, events, breakpoints, locate_steps, witness_evals,
// post_step_changes, t_start, t_end, wall_time_s, cpu_time_s. Invalid options throw
// std::invalid_argument; a failure (chattering, a non-finite state, a model exception) throws
// SolverFailure (flags "chattering", "non_finite_state", "rhs_failure").
StatMap runRkg(HybridOde& model, double t0, Eigen::VectorXd& y, const RkgOptions& opt,
               const RkgSampleFn& on_sample = {}, const RkgEventFn& on_event = {});

// The same integration returning its failures the way runHybridCvode does (status, flag, time,
// worst components, statistics and events computed so far), through an Observer.
HybridResult runHybridRkg(HybridOde& model, double t0, const Eigen::VectorXd& y0, const RkgOptions& opt,
                          Observer* observer = nullptr);

}  // namespace lvsim
