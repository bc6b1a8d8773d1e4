#pragma once
// The frozen closed loop linearized exactly and broken at the actuator command beta_c
// (docs/linear-analysis.md): the model's analytic Jacobian J = df/dy at (t, y) is the closed loop;
// beta_c is affine in the state (d beta_c/dy = c), and beta_c enters the
// loop only as the input of the actuator A(s), x_A' = A_A x_A + B_A beta_c (strictly proper), so
// J = A_ol + b c with b = B_A at the actuator's states. Then the loop transfer with the loop opened
// at beta_c, negative-feedback convention, is L(s) = -c (sI - A_ol)^-1 b.
#include <Eigen/Dense>

#include "model/closed_loop.hpp"
#include "model/linear_analysis.hpp"

namespace lvsim {

struct LoopLinearization {
  Eigen::MatrixXd J;   // closed loop, the model's current mode
  StateSpace loop;     // A = A_ol, B = b, C = -c, D = 0: L(jw) = loopResponse(loop, w)
};

// Throws std::invalid_argument if the model has no actuator (beta_c then enters the mechanics
// directly and the loop cannot be broken without the model's help) or A(s) has feed-through.
LoopLinearization linearizeLoop(ClosedLoopVehicle& model, double t, const Eigen::VectorXd& y);

}  // namespace lvsim
