// KINSOL wrapper and the trim of the frozen closed loop (docs/trim.md) on the synthetic vehicle.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/sim/trim.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "support/closed_loop_vehicle.hpp"

namespace lvsim {
namespace {

// The synthetic loop of closed_loop_vehicle.hpp with the drift gain g3 (rad/m) chosen here.
ClosedLoopVehicle vehicle(double g3, double alpha_w, double q = 2.0e4, AeroConfig aero = {}, StopConfig stop = {},
                          double a0 = 0.9) {
  ControlConfig ctl;
  ctl.filters = test::syntheticFilters();
  ctl.gains = GainSchedule(test::constantGains(a0, 0.69, 0.002, g3, 5e-4));
  return ClosedLoopVehicle(test::constantTable(test::synthetic(q)), ctl, stop, aero,
                           Table1D({0.0}, {alpha_w}));
}

Eigen::VectorXd rhsAt(ClosedLoopVehicle& m, double t, const Eigen::VectorXd& y) {
  Eigen::VectorXd d(m.size());
  m.rhs(t, y.data(), d.data());
  return d;
}

// max_i |a_i - b_i| / max(|b_i|, floor): componentwise relative difference. The trims here are
// 1e-5 .. 1e-1 in SI units; the floor 1e-6 judges the components that are exactly zero at the
// trim (rates, some filter states; ~1e-19 after rounding) absolutely.
constexpr double kZero = 1e-6;
double relDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double floor = kZero) {
  return ((a - b).cwiseAbs().array() / b.cwiseAbs().cwiseMax(floor).array()).maxCoeff();
}

TEST(Kinsol, SolvesASmallNonlinearSystemByNewton) {
  // x^2 + y^2 = 4, x y = 1: root near (1.93, 0.52).
  NonlinearSystem s;
  s.size = 2;
  s.residual = [](const Eigen::VectorXd& u, Eigen::VectorXd& F) {
    F.resize(2);
    F << u(0) * u(0) + u(1) * u(1) - 4, u(0) * u(1) - 1;
  };
  s.jacobian = [](const Eigen::VectorXd& u, Eigen::MatrixXd& J) {
    J.resize(2, 2);
    J << 2 * u(0), 2 * u(1), u(1), u(0);
  };
  KinsolSolver k(s, KinsolOptions{});
  const KinsolResult r = k.solve(Eigen::Vector2d(2, 0.3), Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones());
  ASSERT_TRUE(r.converged) << r.flag_name;
  EXPECT_EQ(r.flag_name, "KIN_SUCCESS");
  const double x = std::sqrt(2 + std::sqrt(3.0)), y = 1 / x;  // x^2 = 2 + sqrt(3)
  EXPECT_NEAR(r.u(0), x, 1e-12);
  EXPECT_NEAR(r.u(1), y, 1e-12);
  EXPECT_LE(r.fnorm, 1e-10);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LE(r.iterations, 8);  // quadratic convergence from a close start
  EXPECT_EQ(r.jacobian_evals, r.iterations);  // exact Newton: a Jacobian per iteration
}

TEST(Kinsol, ReportsAFailureByFlagAndAThrowingResidualByItsText) {
  NonlinearSystem s;
  s.size = 1;
  s.residual = [](const Eigen::VectorXd& u, Eigen::VectorXd& F) { F = Eigen::VectorXd::Constant(1, u(0) * u(0) + 1); };
  s.jacobian = [](const Eigen::VectorXd& u, Eigen::MatrixXd& J) { J = Eigen::MatrixXd::Constant(1, 1, 2 * u(0)); };
  KinsolSolver k(s, KinsolOptions{});
  const KinsolResult r = k.solve(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.flag, 0);
  EXPECT_EQ(r.flag_name.rfind("KIN_", 0), 0u) << r.flag_name;

  s.residual = [](const Eigen::VectorXd& u, Eigen::VectorXd& F) {
    if (u(0) > 1) throw std::runtime_error("out of range");
    F = Eigen::VectorXd::Constant(1, u(0) - 2);
  };
  s.jacobian = [](const Eigen::VectorXd&, Eigen::MatrixXd& J) { J = Eigen::MatrixXd::Ones(1, 1); };
  KinsolSolver k2(s, KinsolOptions{});
  const KinsolResult r2 = k2.solve(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(r2.converged);
  EXPECT_NE(r2.detail.find("out of range"), std::string::npos) << r2.detail;
}

TEST(Trim, DriftTrimEqualsTheDirectLinearSolve) {
  ClosedLoopVehicle m = vehicle(0.0, 0.02);
  TrimSpec spec;  // Drift, Y = Y' = 0
  const TrimResult r = trimAt(m, 0.0, spec);
  EXPECT_EQ(r.kinsol.flag_name, "KIN_SUCCESS");
  // The loop is affine in y: one Newton step lands within the rounding of KINSOL's unequilibrated
  // dense LU, a second one refines it below fnormtol.
  EXPECT_LE(r.kinsol.iterations, 2);
  EXPECT_EQ(r.mode, 0);
  m.setMode(0);
  const Eigen::VectorXd y_lin = linearTrimState(m, 0.0, spec);
  EXPECT_LE(relDiff(r.y, y_lin), 1e-12);
  // Every equation but Y' and Y'' in equilibrium; the lateral acceleration is the force balance's.
  Eigen::VectorXd d = rhsAt(m, 0.0, r.y);
  EXPECT_EQ(d(kDof + kY), r.Y_ddot);
  EXPECT_NE(r.Y_ddot, 0.0);
  d(kY) = d(kDof + kY) = 0;
  EXPECT_LE(d.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(r.y(kY), 0.0);
  EXPECT_EQ(r.y(kDof + kY), 0.0);
  EXPECT_GT(std::abs(r.outputs.alpha), 1e-3);  // the wind trims to a finite alpha and beta
  EXPECT_GT(std::abs(r.y(kBeta)), 1e-4);
}

TEST(Trim, FullTrimIsAnEquilibriumTheRunStaysAt) {
  ClosedLoopVehicle m = vehicle(2e-4, 0.02);
  m.setMode(0);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.size());
  const Eigen::VectorXcd lambda = m.linearize(0.0, zero.data()).eigenvalues;
  ASSERT_LT(lambda.real().maxCoeff(), 0.0) << "the test loop must be stable";
  TrimSpec spec;
  spec.kind = TrimKind::Full;
  const TrimResult r = trimAt(m, 0.0, spec);
  ASSERT_EQ(r.kinsol.flag_name, "KIN_SUCCESS");
  const Eigen::VectorXd y_lin = linearTrimState(m, 0.0, spec);
  EXPECT_LE(relDiff(r.y, y_lin), 1e-12);
  EXPECT_LE(rhsAt(m, 0.0, r.y).cwiseAbs().maxCoeff(), 1e-10);  // every derivative, accelerations included
  EXPECT_NE(r.y(kY), 0.0);  // the drift the g3 Y term needs

  // The frozen loop (constant table, constant alpha_w) started at the trim stays there.
  CvodeOptions o;
  o.rtol = 1e-10, o.atol = 1e-14, o.jacobian = JacobianKind::analytic;
  DriverOptions d;
  d.t0 = 0, d.t_final = 10;
  const HybridResult h = runHybridCvode(m, r.y, o, d);
  ASSERT_EQ(h.status, RunStatus::ok) << h.message;
  EXPECT_LE(relDiff(h.y_end, r.y), 1e-10);
  EXPECT_TRUE(h.events.empty());
}

TEST(Trim, FullTrimWithoutDriftFeedbackIsSingularAndSaysWhy) {
  ClosedLoopVehicle m = vehicle(0.0, 0.02);  // g3 = 0: Y enters no equation
  TrimSpec spec;
  spec.kind = TrimKind::Full;
  try {
    trimAt(m, 0.0, spec);
    FAIL() << "expected a singular trim";
  } catch (const TrimError& e) {
    EXPECT_EQ(e.reason(), "singular");
    const std::string w = e.what();
    EXPECT_NE(w.find("t = 0 s"), std::string::npos) << w;
    EXPECT_NE(w.find("Y is undetermined"), std::string::npos) << w;
  }
}

// Rigid DC balance (docs/trim.md): with the attitude gain a0 above the static-stability bound the
// engine on the stop is pulled off it (no trim); below it the trim rests on the stop.
TEST(Trim, AStrongWindTrimsOntoTheGimbalStopOnlyBelowTheStaticGainBound) {
  StopConfig stop;
  stop.beta_max = 0.02;  // rad: below the free trim's |beta| at this wind
  ClosedLoopVehicle stable = vehicle(0.0, 0.2, 4e4, AeroConfig{}, stop);
  ASSERT_GT(std::abs(linearTrimState(stable, 0.0, TrimSpec{})(kBeta)), stop.beta_max);
  try {
    trimAt(stable, 0.0, TrimSpec{});
    FAIL() << "expected no consistent mode";
  } catch (const TrimError& e) {
    EXPECT_EQ(e.reason(), "mode");
    EXPECT_NE(std::string(e.what()).find("pulled off"), std::string::npos) << e.what();
  }

  ClosedLoopVehicle m = vehicle(0.0, 0.2, 4e4, AeroConfig{}, stop, 0.1);
  m.setMode(0);
  const Eigen::VectorXd free = linearTrimState(m, 0.0, TrimSpec{});
  ASSERT_GT(std::abs(free(kBeta)), stop.beta_max) << "the free trim must lie beyond the stop";
  const TrimResult r = trimAt(m, 0.0, TrimSpec{});
  const int s = free(kBeta) > 0 ? 1 : -1;
  EXPECT_EQ(r.mode, s);
  EXPECT_EQ(r.y(kBeta), s * stop.beta_max);
  EXPECT_EQ(r.y(kDof + kBeta), 0.0);
  EXPECT_GT(s * m.freeGimbalAcceleration(0.0, r.y.data(), s), 0.0);  // the engine pushes into the stop
  Eigen::VectorXd d = rhsAt(m, 0.0, r.y);
  d(kY) = d(kDof + kY) = 0;
  EXPECT_LE(d.cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(r.solves, 2);
}

// E26 with a C_N(alpha) that is linear (the Section 2 slope) gives back the linear trim; a curved
// one converges by Newton in several iterations to a root of the table equations.
TEST(Trim, NonlinearAeroTrimUsesTheTableAboveAlphaUp) {
  const PhysicalPoint p = test::syntheticPoint(2.0e4);
  auto table = [&](double curvature) {
    std::vector<double> alphas;
    for (int i = 0; i <= 20; ++i) alphas.push_back(i * 0.01);
    Eigen::MatrixXd cn(1, alphas.size()), xcp(1, alphas.size());
    for (std::size_t j = 0; j < alphas.size(); ++j) {
      cn(0, j) = p.C_Nalpha * alphas[j] * (1 + curvature * alphas[j]);
      xcp(0, j) = p.x_cp;
    }
    return AeroTable2D({0.0}, alphas, cn, xcp);
  };
  AeroConfig aero;
  aero.nonlinear = true;
  aero.table = table(0.0);
  ClosedLoopVehicle lin = vehicle(0.0, 0.06), m = vehicle(0.0, 0.06, 2.0e4, aero);
  const TrimResult r = trimAt(m, 0.0, TrimSpec{});
  EXPECT_EQ(r.mode, 3);  // free gimbal, table regime
  ASSERT_GT(std::abs(r.outputs.alpha), aero.alpha_up);
  EXPECT_LE(relDiff(r.y, linearTrimState(lin, 0.0, TrimSpec{})), 1e-12);

  aero.table = table(3.0);
  ClosedLoopVehicle curved = vehicle(0.0, 0.06, 2.0e4, aero);
  const TrimResult rc = trimAt(curved, 0.0, TrimSpec{});
  EXPECT_EQ(rc.mode, 3);
  EXPECT_LE(rc.kinsol.fnorm, 1e-10);
  Eigen::VectorXd d = rhsAt(curved, 0.0, rc.y);
  d(kY) = d(kDof + kY) = 0;
  EXPECT_LE(d.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(relDiff(rc.y, r.y), 1e-3);  // the curvature moved the trim
}

}  // namespace
}  // namespace lvsim
