#pragma once
// Thin RAII wrapper of SUNDIALS CVODE 6.4.1 around a HybridOde (Cantera CVodesIntegrator style):
// options, extern "C" trampolines that turn model exceptions into CVODE return codes, one-step
// advance with stop time and roots, per-segment statistics, and a SolverFailure on any error.
// SUNDIALS types stay in the .cpp (pImpl), so callers never include SUNDIALS headers.
#include <Eigen/Dense>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/solvers/adaptive_stepper.hpp"
#include "lvsim/solvers/solver_failure.hpp"
#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

enum class CvodeMethod { bdf, adams };
enum class LinearSolverKind { dense, klu };
enum class JacobianKind { analytic, dq };
// Newton (a linear solve with I - gamma J per iteration) or fixed-point (functional) iteration
// y <- y_n + gamma f(y), which needs neither Jacobian nor linear solver and converges while
// gamma ||J|| < 1 (a non-stiff problem at the step sizes the accuracy asks for; Adams' use).
enum class NonlinearSolverKind { newton, fixed_point };

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::bdf;
  double rtol = 1e-8;
  double atol = 1e-12;           // scalar absolute tolerance, used when atol_vec is empty
  std::vector<double> atol_vec;  // per-component absolute tolerances (model.size() entries)
  int max_order = 0;             // 0: CVODE's default (5 for BDF, 12 for Adams)
  bool stald = false;            // BDF stability-limit detection (lightly damped modes)
  NonlinearSolverKind nonlinear_solver = NonlinearSolverKind::newton;
  int fixed_point_m = 0;         // fixed point: Anderson acceleration depth (0: plain iteration)
  // The two Newton options below are not used by fixed_point (validateOptions refuses a
  // non-default value there).
  LinearSolverKind linear_solver = LinearSolverKind::dense;
  // dq: CVODE's difference-quotient Jacobian (dense only: CVODE has no sparse DQ, so KLU requires
  // analytic, built from HybridOde::jacobian on the fixed pattern HybridOde::jacobianPattern).
  JacobianKind jacobian = JacobianKind::dq;
  double h0 = 0, hmin = 0, hmax = 0;  // 0: CVODE's estimate / no bound
  // Internal steps allowed between consecutive output times (CVODE's mxstep meaning). Enforced by
  // the wrapper: in CV_ONE_STEP mode CVODE's own counter never trips.
  long max_steps = 500;
  BreakpointPolicy breakpoints = BreakpointPolicy::reinit;
};

// Throws std::invalid_argument naming the offending option.
void validateOptions(const CvodeOptions& opt, const HybridOde& model);

enum class CvodeReturn { step, tstop, root };

class CvodeIntegrator {
 public:
  // CVodeInit at (t0, y0) with the root set of the model's current mode.
  CvodeIntegrator(HybridOde& model, const CvodeOptions& opt, double t0, const Eigen::VectorXd& y0);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // New segment: CVodeReInit at (t, y), the root set of the model's current mode, counters and
  // timers zeroed. The stop time must be set again afterwards (6.4.1 cannot clear it).
  void reinit(double t, const Eigen::VectorXd& y);
  void setStopTime(double tstop);
  // One internal step (CV_ONE_STEP). Returns the time and solution CVODE returned: the step end,
  // the stop time, or a root. Throws SolverFailure on any negative flag.
  CvodeReturn step(double tout, double& t, Eigen::VectorXd& y);
  // max_steps: throws SolverFailure("CV_TOO_MUCH_WORK") if more internal steps than allowed were
  // taken since the last resetWorkCounter() (the driver calls that at each output time).
  void checkWork() const;
  void resetWorkCounter() { steps_since_output_ = 0; }
  // Interpolated solution at t within the last step (CVodeGetDky, k = 0).
  void interpolate(double t, Eigen::VectorXd& y) const;
  std::vector<int> rootsFound() const;  // CVodeGetRootInfo: +1/-1 per witness, 0 none

  long numSteps() const;  // in this segment
  double currentTime() const;  // CVODE's internal time t_n (the end of the last step)
  double lastStep() const;
  // CVODE's counters of this segment under snake_case keys, plus t_start, t_end, and the wall and
  // CPU time of the segment from its (re)initialisation to this call (read here, not per step).
  StatMap segmentStats() const;
  StepCounters stepCounters() const;  // the per-step subset, without allocating
  // A failure at t (default: CVODE's current time) with the worst weighted local errors. If the
  // rhs returned non-finite values at or after the current time, the detail says so.
  SolverFailure failure(const std::string& flag, const std::string& detail) const;
  SolverFailure failure(const std::string& flag, const std::string& detail, double t) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  long steps_since_output_ = 0;
};

}  // namespace lvsim
