#include "sim/linear.hpp"

#include <stdexcept>

namespace lvsim {

LoopLinearization linearizeLoop(ClosedLoopVehicle& model, double t, const Eigen::VectorXd& y) {
  const auto& lay = model.layout();
  if (lay.actuator < 0) throw std::invalid_argument("linearize: breaking the loop at beta_c needs the actuator (control.actuator = true)");
  const StateSpace act = makeActuator().realizeFactored();
  if (act.D != 0 || act.size() != lay.n_actuator) throw std::invalid_argument("linearize: the actuator must be strictly proper");
  LoopLinearization r;
  model.jacobian(t, y.data(), r.J);
  const int n = model.size();
  // c = d beta_c / dy: beta_c is affine in y (the printed Option 2 form adds g4 Y'', affine too), so
  // the difference of unit states is exact up to rounding.
  Eigen::RowVectorXd c(n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  const double c0 = model.outputs(t, e.data()).beta_c;
  for (int k = 0; k < n; ++k) {
    e(k) = 1.0;
    c(k) = model.outputs(t, e.data()).beta_c - c0;
    e(k) = 0.0;
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b.segment(lay.actuator, lay.n_actuator) = act.B;
  r.loop.A = r.J - b * c;
  r.loop.B = b;
  r.loop.C = -c;
  r.loop.D = 0;
  return r;
}

}  // namespace lvsim
