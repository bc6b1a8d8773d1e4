#pragma once
// The frozen closed loop linearized exactly and broken at the actuator command beta_c
// (docs/linear-analysis.md): the model's analytic Jacobian J = df/dy at (t, y) is the closed loop;
// beta_c is affine in the state (d beta_c/dy = c), and beta_c enters the
// loop only as the input of the actuator A(s), x_A' = A_A x_A + B_A beta_c (strictly proper), so
// J = A_ol + b c with b = B_A at the actuator's states. Then the loop transfer with the loop opened
// at beta_c, negative-feedback convention, is L(s) = -c (sI - A_ol)^-1 b.
#include <Eigen/Dense>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/model/linear_analysis.hpp"
#include "lvsim/sim/trim.hpp"

namespace lvsim {

struct LoopLinearization {
  Eigen::MatrixXd J;   // closed loop, the model's current mode
  StateSpace loop;     // A = A_ol, B = b, C = -c, D = 0: L(jw) = loopResponse(loop, w)
};

// Throws std::invalid_argument if the model has no actuator (beta_c then enters the mechanics
// directly and the loop cannot be broken without the model's help) or A(s) has feed-through.
LoopLinearization linearizeLoop(ClosedLoopVehicle& model, double t, const Eigen::VectorXd& y);

// The state groups of the mode identification: rigid (Y, phi and their rates), engine (beta,
// beta'), bending_i (eta_i, eta_i'), slosh_j (Ys_j, Ys_j'), filter (the control filters and z_I),
// actuator (A(s)). names[g] is group g's name, of_state[k] the group of state k.
struct ModeGroups {
  std::vector<std::string> names;
  std::vector<int> of_state;
  int bending(int i) const { return 2 + i; }  // i = 0..2
  int slosh(int j) const { return 5 + j; }    // j = 0..2
};
ModeGroups modeGroups(const ClosedLoopVehicle& model);

// The class of each crossing (docs/linear-analysis.md): a crossing within 15 % (in frequency) of a
// lightly damped (zeta < 0.3) bending or slosh pole of the open loop belongs to the nearest such
// mode (its gain or phase stabilization margin); the others are the rigid band's: the lowest gain
// crossover there is the rigid-body PM, phase crossovers below it are low-frequency aerodynamic GMs,
// the first one above it is the high-frequency GM, any further one is "rigid_band_other".
struct CrossingClasses {
  std::vector<std::string> names;  // class code -> name: aero_gm_low rigid_pm rigid_gm_high rigid_band_other, then groups
  std::vector<int> of_crossing;
};
CrossingClasses classifyCrossings(const std::vector<Crossing>& crossings, const std::vector<Eigenmode>& open_modes,
                                  const ModeGroups& groups);

// One frozen time: the trim, the loop broken at beta_c, the modes of the closed and open loops.
struct FrozenLinearization {
  TrimResult trim;
  LoopLinearization lin;
  std::vector<Eigenmode> closed, open;
};
// Throws TrimError (no trim) or std::invalid_argument (no actuator).
FrozenLinearization linearizeAt(ClosedLoopVehicle& model, double t, const TrimSpec& spec, const ModeGroups& groups);

// The frequencies the grid is dense around: the lightly damped (zeta < 0.3) oscillatory poles of
// the open and closed loops.
std::vector<double> modalFrequencies(const FrozenLinearization& f);

// A frozen time on a frequency grid: L(jw) (loopResponse, the function tests/sim/test_linear_loop.cpp
// checks against the simulation), every crossing with its class, and for each bending and slosh
// group its least damped oscillatory open-loop pole's frequency and the loop gain there,
// 20 log10 |L(j w)| (dB; NaN if the group has no such pole): a gain-stabilized mode's margin is
// minus that gain.
struct FrozenResponse {
  FrozenLinearization f;
  std::vector<std::complex<double>> L;
  std::vector<Crossing> crossings;
  CrossingClasses classes;
  std::vector<double> flex_omega, flex_gain_db;  // bending_1..3, slosh_1..3
};
FrozenResponse respondOnGrid(FrozenLinearization f, const std::vector<double>& grid, const ModeGroups& groups);

}  // namespace lvsim
