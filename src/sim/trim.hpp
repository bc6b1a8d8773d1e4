#pragma once
// Trim of the frozen closed loop (docs/trim.md): at a flight time t* the coefficients, gains and
// the wind angle alpha_w(t*) are held constant, and a state y* is sought at which chosen state
// equations of ClosedLoopVehicle are in equilibrium (ydot_i = 0):
//   Full:  every state equation (beta, Y, phi, eta, Ys, their rates, filters, z_I, actuator);
//          the drift Y is an unknown (it exists only where the loop feeds Y back, g3 != 0).
//   Drift: every equation but Y' = Y-dot and Y'' = f_Y: Y and Y' are given (drift, drift rate),
//          the lateral acceleration Y'' is whatever the force balance leaves (the quasi-steady trim).
// On the gimbal stop (|beta| would exceed beta_max) beta = s beta_max, beta' = 0 are fixed and their
// equations dropped (the model's held mode); the engine must push into the stop. With the nonlinear
// aero option the regime (linear below alpha_up, table above) is the one consistent with the trim's
// alpha. Unknowns and equations are the same index set; KINSOL solves them (Newton, line search,
// the model's analytic Jacobian).
#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/solvers/kinsol_solver.hpp"

namespace lvsim {

enum class TrimKind { Full, Drift };
const char* toString(TrimKind k);

struct TrimSpec {
  TrimKind kind = TrimKind::Drift;
  double drift = 0;       // Y [m] (Drift only)
  double drift_rate = 0;  // Y' [m/s] (Drift only)
  KinsolOptions kinsol;
};

struct TrimResult {
  double t = 0;
  Eigen::VectorXd y;        // the trimmed state
  int mode = 0;             // the model's mode at the trim (gimbal side + 3 * aero table)
  Outputs outputs;          // alpha, beta_A, BM_x, accel ... at the trim
  double Y_ddot = 0;        // lateral acceleration left by the trim (0 for Full)
  KinsolResult kinsol;      // of the last solve
  int solves = 0;           // KINSOL solves (1 + mode changes)
  std::string worst;        // state whose equation has the largest scaled residual
};

// A trim that does not exist or was not found: reason "singular" (no isolated equilibrium), "mode"
// (no consistent gimbal/aero mode) or "kinsol" (KINSOL's flag). what(): one line with the time, the
// flag and the worst residual.
class TrimError : public std::runtime_error {
 public:
  TrimError(std::string reason, std::string flag, double t, std::string worst, double worst_value,
            const std::string& detail);
  const std::string& reason() const { return reason_; }
  const std::string& flag() const { return flag_; }
  double t() const { return t_; }
  const std::string& worst() const { return worst_; }
  double worstValue() const { return worst_value_; }

 private:
  std::string reason_, flag_;
  double t_;
  std::string worst_;
  double worst_value_;
};

// The trim at t. Leaves the model in the trim's mode (so a run can start from it). Throws TrimError.
TrimResult trimAt(ClosedLoopVehicle& model, double t, const TrimSpec& spec);

// The direct solve of the same equations in the model's current mode (equilibrated full-pivot LU and
// one step of iterative refinement, from the unknowns at zero; exact for linear aero, where the loop
// is affine in y): the check of trimAt. Throws
// TrimError("singular") if the equations have no isolated solution.
Eigen::VectorXd linearTrimState(ClosedLoopVehicle& model, double t, const TrimSpec& spec);

// "trim" -> Full, "trim-drift" -> Drift (drift and drift rate 0): the `lvsim run --init` values.
// Throws std::invalid_argument on anything else.
Eigen::VectorXd trimInitialState(ClosedLoopVehicle& model, double t0, const std::string& init);

}  // namespace lvsim
