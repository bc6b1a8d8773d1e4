#include "lvsim/sim/linear.hpp"

#include <cmath>
#include <limits>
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

ModeGroups modeGroups(const ClosedLoopVehicle& model) {
  ModeGroups g;
  g.names = {"rigid", "engine", "bending_1", "bending_2", "bending_3", "slosh_1", "slosh_2", "slosh_3", "filter", "actuator"};
  const int dof_group[kDof] = {1, 0, 0, 2, 3, 4, 5, 6, 7};  // beta, Y, phi, eta_1..3, Ys_1..3
  const auto& lay = model.layout();
  g.of_state.assign(static_cast<std::size_t>(model.size()), 8);
  for (int k = 0; k < kDof; ++k) g.of_state[k] = g.of_state[kDof + k] = dof_group[k];
  for (int k = 0; k < lay.n_actuator; ++k) g.of_state[lay.actuator + k] = 9;
  return g;
}

CrossingClasses classifyCrossings(const std::vector<Crossing>& crossings, const std::vector<Eigenmode>& open_modes,
                                  const ModeGroups& groups) {
  CrossingClasses cc;
  cc.names = {"aero_gm_low", "rigid_pm", "rigid_gm_high", "rigid_band_other"};
  const int first_group = static_cast<int>(cc.names.size());
  for (const std::string& n : groups.names) cc.names.push_back(n);
  std::vector<int> band;  // -1: the rigid band
  for (const Crossing& x : crossings) {
    int best = -1;
    double dist = std::log(1.15);
    for (const Eigenmode& m : open_modes) {
      const bool flex = m.group >= groups.bending(0) && m.group <= groups.slosh(2);
      if (!flex || m.lambda.imag() <= 0 || m.zeta() >= 0.3 || x.w <= 0) continue;
      const double d = std::abs(std::log(x.w / m.omega()));
      if (d < dist) dist = d, best = m.group;
    }
    band.push_back(best);
  }
  double w_c = -1;  // the rigid gain crossover
  for (std::size_t k = 0; k < crossings.size() && w_c < 0; ++k)
    if (band[k] < 0 && crossings[k].kind == CrossingKind::Gain) w_c = crossings[k].w;
  bool high_seen = false;
  for (std::size_t k = 0; k < crossings.size(); ++k) {
    const Crossing& x = crossings[k];
    int cls = 3;
    if (band[k] >= 0) cls = first_group + band[k];
    else if (x.kind == CrossingKind::Gain && x.w == w_c) cls = 1;
    else if (x.kind == CrossingKind::Phase && (w_c < 0 || x.w < w_c)) cls = w_c < 0 ? 3 : 0;
    else if (x.kind == CrossingKind::Phase && !high_seen) cls = 2, high_seen = true;
    cc.of_crossing.push_back(cls);
  }
  return cc;
}

FrozenLinearization linearizeAt(ClosedLoopVehicle& model, double t, const TrimSpec& spec, const ModeGroups& groups) {
  FrozenLinearization f;
  f.trim = trimAt(model, t, spec);
  model.setMode(f.trim.mode);
  f.lin = linearizeLoop(model, t, f.trim.y);
  const int ng = static_cast<int>(groups.names.size());
  f.closed = identifyModes(f.lin.J, groups.of_state, ng);
  f.open = identifyModes(f.lin.loop.A, groups.of_state, ng);
  return f;
}

std::vector<double> modalFrequencies(const FrozenLinearization& f) {
  std::vector<double> w;
  for (const auto* modes : {&f.closed, &f.open})
    for (const Eigenmode& m : *modes)
      if (m.lambda.imag() > 0 && std::abs(m.zeta()) < 0.3) w.push_back(m.omega());
  return w;
}

FrozenResponse respondOnGrid(FrozenLinearization f, const std::vector<double>& grid, const ModeGroups& groups) {
  FrozenResponse r;
  r.f = std::move(f);
  for (double w : grid) r.L.push_back(loopResponse(r.f.lin.loop, w));
  r.crossings = stabilityMargins(r.f.lin.loop, grid);
  r.classes = classifyCrossings(r.crossings, r.f.open, groups);
  for (int g = groups.bending(0); g <= groups.slosh(2); ++g) {
    const Eigenmode* least = nullptr;
    for (const Eigenmode& m : r.f.open)
      if (m.group == g && m.lambda.imag() > 0 && (!least || m.zeta() < least->zeta())) least = &m;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.flex_omega.push_back(least ? least->omega() : nan);
    r.flex_gain_db.push_back(least ? 20.0 * std::log10(std::abs(loopResponse(r.f.lin.loop, least->omega()))) : nan);
  }
  return r;
}

}  // namespace lvsim
