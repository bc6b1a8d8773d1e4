// The closed-loop vehicle: coefficient interpolation, Jacobian, acceleration paths, the frozen
// (LTI) solution, and the gimbal-stop mode logic (equations-notes §3, §5, §6, E8, E9, E26).
#include <gtest/gtest.h>

#include <random>

#include "lvsim/model/closed_loop.hpp"
#include "support/closed_loop_vehicle.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

constexpr double kT = 60;  // the synthetic point's flight time

const Case kLoops[] = {{}, {ControlOption::One, NotchOption::B}, {ControlOption::One, NotchOption::C},
                       {ControlOption::Two}, {ControlOption::One, NotchOption::A, true},
                       {ControlOption::Two, NotchOption::A, true, true}};

Eigen::VectorXd randomState(int n, std::mt19937_64& rng, double scale = 1e-2) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = u(rng);
  return y;
}

Eigen::VectorXd rk4(ClosedLoopVehicle& v, Eigen::VectorXd y, double t_end, int steps) {
  const double h = t_end / steps;
  for (int n = 0; n < steps; ++n) y = rk4Step(v, n * h, y, h);
  return y;
}

// Central differences; the map is affine in y (piecewise quadratic with the bilinear aero table),
// so they carry rounding only, about 1e-16 |ydot|/h.
Eigen::MatrixXd finiteDifferenceJacobian(ClosedLoopVehicle& v, double t, const Eigen::VectorXd& y, double h) {
  Eigen::MatrixXd J(v.size(), v.size());
  for (int k = 0; k < v.size(); ++k) {
    Eigen::VectorXd yp = y, ym = y;
    yp(k) += h, ym(k) -= h;
    J.col(k) = (rhs(v, t, yp) - rhs(v, t, ym)) / (2 * h);
  }
  return J;
}

// Entry (i, k) of the two Jacobians with columns scaled by the state magnitude s_k (1e-2) must
// agree to 1e-7 of row i's largest scaled entry: FD rounding is ~1e-16 |ydot_i|/h = 1e-12 of it.
void expectJacobiansAgree(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jfd) {
  for (int i = 0; i < J.rows(); ++i) {
    const double row = J.row(i).cwiseAbs().maxCoeff();
    for (int k = 0; k < J.cols(); ++k)
      ASSERT_LE(std::abs(J(i, k) - Jfd(i, k)), 1e-7 * row) << "d ydot_" << i << " / d y_" << k;
  }
}

// Section 2 of a random physical point at each time (seeded).
std::vector<Section2> randomNodes(unsigned seed, const std::vector<double>& times) {
  std::mt19937_64 rng(seed);
  std::vector<Section2> nodes;
  for (double t : times) {
    PhysicalPoint p = test::randomPhysicalPoint(rng);
    p.t = t;
    nodes.push_back(computeSection2(p, Variant::Resolved));
  }
  return nodes;
}

}  // namespace

// ----- coefficient table ------------------------------------------------------------------------

TEST(CoefficientTable, EveryFieldInterpolatesLikeTable1D) {
  const std::vector<double> times = {0, 10, 25, 60};
  std::vector<Section2> nodes = randomNodes(11, times);
  for (Interp interp : {Interp::Linear, Interp::Cubic}) {
    const CoefficientTable table(times, nodes, interp);
    for (double t : {-5.0, 0.0, 3.7, 10.0, 31.0, 60.0, 80.0}) {
      Section2 got;
      table.evaluate(t, got);
      EXPECT_EQ(got.t, t);
      std::vector<double> vals[4];
      for (int n = 0; n < 4; ++n)
        visitSection2([&](const FieldInfo&, double& x) { vals[n].push_back(x); }, nodes[n]);
      int f = 0;
      visitSection2(
          [&](const FieldInfo& info, double& x) {
            const Table1D ref(times, {vals[0][f], vals[1][f], vals[2][f], vals[3][f]}, interp);
            // Same formula as Table1D in a different evaluation order: a few ulps of the values.
            const double scale = std::abs(vals[0][f]) + std::abs(vals[1][f]) + std::abs(vals[2][f]) + std::abs(vals[3][f]);
            EXPECT_NEAR(x, ref(t), 1e-14 * scale) << info.name << " t " << t;
            ++f;
          },
          got);
    }
  }
}

// The segment hint (a caller stepping in time) only skips the binary search: the same values bit
// for bit as without it, whatever the hint holds (forward, backward, on the knots, outside, stale).
TEST(CoefficientTable, SegmentHintGivesTheSameValues) {
  const std::vector<double> times = {0, 10, 25, 60, 61};
  std::vector<Section2> nodes = randomNodes(12, times);
  for (Interp interp : {Interp::Linear, Interp::Cubic}) {
    CoefficientTable table(times, nodes, interp);
    table.computeCascadeTables();
    std::size_t hint = 3;  // stale at the start
    for (double t : {3.7, 4.0, 9.999, 10.0, 10.5, 24.0, 60.0, 60.5, 61.0, 70.0, 2.0, -1.0, 0.0, 25.0, 12.0}) {
      Section2 plain, hinted;
      table.evaluate(t, plain);
      table.evaluate(t, hinted, &hint);
      std::vector<double> a, b;
      visitSection2([&](const FieldInfo&, double& x) { a.push_back(x); }, plain);
      visitSection2([&](const FieldInfo&, double& x) { b.push_back(x); }, hinted);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "field " << k << " t " << t;
      CascadeCoefficients ka, kb;
      table.evaluateCascade(t, false, ka);
      table.evaluateCascade(t, false, kb, &hint);
      for (std::size_t k = 0; k < ka.K.size(); ++k) EXPECT_EQ(ka.K[k], kb.K[k]) << "K" << k << " t " << t;
    }
  }
}

TEST(CoefficientTable, CascadeTablesInterpolateLinearlyBetweenNodeSets) {
  const std::vector<double> times = {50, 70};
  std::vector<Section2> nodes = {synthetic(1.5e4), synthetic(2.5e4)};
  nodes[0].t = 50, nodes[1].t = 70;
  CoefficientTable table(times, nodes);
  table.computeCascadeTables();
  const CascadeCoefficients k0 = computeCascade(nodes[0], true), k1 = computeCascade(nodes[1], true);
  CascadeCoefficients at_node, mid;
  table.evaluateCascade(50, true, at_node);
  table.evaluateCascade(55, true, mid);
  EXPECT_TRUE(at_node.locked && mid.locked);
  for (int n = 67; n <= 163; ++n) {
    EXPECT_EQ(at_node.K[n], k0.K[n]) << n;
    EXPECT_NEAR(mid.K[n], 0.75 * k0.K[n] + 0.25 * k1.K[n], 1e-15 * (std::abs(k0.K[n]) + std::abs(k1.K[n]))) << n;
  }
  for (int n = 1; n <= 9; ++n) EXPECT_NEAR(mid.Q[n], 0.75 * k0.Q[n] + 0.25 * k1.Q[n], 1e-15 * (std::abs(k0.Q[n]) + std::abs(k1.Q[n])));
}

TEST(CoefficientTable, BadInputIsRejected) {
  const Section2 c = synthetic(2e4);
  EXPECT_THROW(CoefficientTable({1, 1}, {c, c}), std::invalid_argument);
  EXPECT_THROW(CoefficientTable({1}, {c, c}), std::invalid_argument);
  Section2 bad = c;
  bad.N_bl(1, 2) = std::nan("");
  try {
    CoefficientTable({0, 1}, {c, bad});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("N_bl(2,3)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("node 2"), std::string::npos) << e.what();
  }
}

// ----- layout, outputs, configuration -----------------------------------------------------------

TEST(ClosedLoop, LayoutNamesAndUnits) {
  ClosedLoopVehicle v1 = makeVehicle({});
  // 18 mechanical + F_N A (2 + 2) + F_rg (1) + F_a (1) + actuator (4).
  EXPECT_EQ(v1.size(), 28);
  EXPECT_EQ(v1.stateNames().size(), 28u);
  EXPECT_EQ(v1.stateUnits().size(), 28u);
  EXPECT_EQ(v1.stateNames()[v1.layout().rate], "F_rg.x1");
  EXPECT_EQ(v1.stateUnits()[v1.layout().rate], "rad/s");
  EXPECT_EQ(v1.stateUnits()[v1.layout().pos + 1], "rad s");
  ClosedLoopVehicle v2 = makeVehicle({ControlOption::Two, NotchOption::A, true});
  // F_pg (2 + 2) + F_rg Option 2 (2 + 2 + 1) + F_a (1) + z_I + actuator (4).
  EXPECT_EQ(v2.size(), 18 + 4 + 5 + 1 + 1 + 4);
  EXPECT_EQ(v2.stateNames()[v2.layout().z_I], "z_I");
  EXPECT_EQ(v2.stateUnits()[v2.layout().z_I], "rad s");
  EXPECT_EQ(v2.stateNames()[v2.layout().pos], "F_pg.x1");
  const Eigen::VectorXd y = Eigen::VectorXd::Zero(v2.size());
  const Outputs o = v2.outputs(kT, y.data());
  EXPECT_EQ(o.values().size(), static_cast<Eigen::Index>(v2.outputNames().size()));
  EXPECT_EQ(v2.outputNames().size(), v2.outputUnits().size());
}

TEST(ClosedLoop, Option2SignalsFollowTheControlLaw) {
  for (bool printed : {false, true}) {
    ClosedLoopVehicle v = makeVehicle({ControlOption::Two, NotchOption::A, true, printed});
    std::mt19937_64 rng(5);
    const Eigen::VectorXd y = randomState(v.size(), rng);
    const Outputs o = v.outputs(kT, y.data());
    const Section2 c = synthetic(2e4);
    const auto& L = v.layout();
    const FilterConstants fc = test::syntheticFilters();
    const LinearBlock pg(makeF_pg(fc).realizeFactored()), rg(makeF_rg2(fc).realizeFactored()),
        fa(makeF_a(fc).realizeFactored()), act(makeActuator().realizeFactored());
    EXPECT_NEAR(o.alpha, y(kPhi) - y(kDof + kY) / c.V + 0.02, 1e-17);
    EXPECT_NEAR(o.phi_i, y(kPhi) + c.Yp_G.dot(y.segment<3>(kEta)), 1e-17);
    EXPECT_NEAR(o.r_i, y(kDof + kPhi) + c.Yp_RG.dot(y.segment<3>(kDof + kEta)), 1e-17);
    EXPECT_NEAR(o.q_alpha, c.q * o.alpha, 1e-12 * std::abs(c.q * o.alpha));
    const Eigen::VectorXd yd = rhs(v, kT, y);
    const double drift = printed ? 5e-4 * yd(kDof + kY) : 5e-4 * y(kDof + kY);  // g4 Y'' (E8 printed) or g4 Y'
    const double w = pg.output(y.data() + L.pos, 0);
    const double beta_c = 0.9 * w + 0.2 * y(L.z_I) + 0.69 * rg.output(y.data() + L.rate, 0) +
                          0.002 * fa.output(y.data() + L.accel, 0) + drift;
    EXPECT_NEAR(o.beta_c, beta_c, 1e-15);
    EXPECT_NEAR(o.beta_A, act.output(y.data() + L.actuator, 0), 1e-17);
    EXPECT_NEAR(yd(L.z_I), w, 1e-17);  // z_I' = w (E9)
  }
}

TEST(ClosedLoop, ConfigurationErrors) {
  const Section2 c = synthetic(2e4);
  ControlConfig ctl;
  ctl.option = ControlOption::Two;
  ctl.filters = test::syntheticFilters();
  ctl.option2_printed_form = true;
  ctl.actuator = false;
  EXPECT_THROW(ClosedLoopVehicle(test::constantTable(c), ctl, {}, {}, Table1D()), std::invalid_argument);
  ctl.option2_printed_form = false;
  StopConfig stop;
  stop.release_eps = -1;
  EXPECT_THROW(ClosedLoopVehicle(test::constantTable(c), ctl, stop, {}, Table1D()), std::invalid_argument);
  AeroConfig aero;
  aero.nonlinear = true;
  EXPECT_THROW(ClosedLoopVehicle(test::constantTable(c), ctl, {}, aero, Table1D()), std::invalid_argument);
  ClosedLoopOptions opt;
  opt.accel = AccelMethod::CascadeTables;
  EXPECT_THROW(ClosedLoopVehicle(test::constantTable(c), ctl, {}, {}, Table1D(), opt), std::invalid_argument);
  ctl.filters.omega_a = std::nan("");
  EXPECT_THROW(ClosedLoopVehicle(test::constantTable(c), ctl, {}, {}, Table1D()), std::invalid_argument);
}

TEST(ClosedLoop, BreakpointsCollectGainsKnotsAndWind) {
  std::vector<Section2> nodes = {synthetic(2e4), synthetic(2e4)};
  ControlConfig ctl;
  ctl.filters = test::syntheticFilters();
  GainScheduleParams g = test::constantGains(0.9, 0.69, 0, 0, 0);
  g.TGC5 = 33;
  ctl.gains = GainSchedule(g);
  const Table1D wind({5, 20, 40}, {0, 0.01, 0});
  ClosedLoopVehicle v(CoefficientTable({10, 50}, nodes), ctl, {}, {}, wind);
  EXPECT_EQ(v.breakpoints(0, 45), (std::vector<double>{5, 10, 20, 33, 40}));
  EXPECT_EQ(v.breakpoints(10, 40), (std::vector<double>{20, 33, 40}));
  ClosedLoopOptions opt;
  opt.coefficient_breaks = opt.wind_breaks = false;
  ClosedLoopVehicle w(CoefficientTable({10, 50}, nodes), ctl, {}, {}, wind, opt);
  EXPECT_EQ(w.breakpoints(-1, 100), (std::vector<double>{0, 33}));
}

// ----- linear structure ---------------------------------------------------------------------------

TEST(ClosedLoop, SyntheticLoopIsStableApartFromDrift) {
  for (const Case& k : kLoops) {
    ClosedLoopVehicle v = makeVehicle(k);
    const Linearization L = v.linearize(kT, Eigen::VectorXd::Zero(v.size()).eval().data());
    // g3 = 0 and f has no Y term: the drift Y is a pure integrator (an exact zero column).
    EXPECT_EQ(L.J.col(kY).cwiseAbs().maxCoeff(), 0.0);
    int zeros = 0;
    for (const auto& l : L.eigenvalues) {
      if (std::abs(l) < 1e-8) ++zeros;
      else EXPECT_LT(l.real(), -1e-3) << "option " << int(k.option) << " notch " << int(k.notch) << " " << l;
    }
    EXPECT_EQ(zeros, 1);
    EXPECT_GT(L.stiffness_ratio, 100.0);  // actuator/filters (~100 rad/s) vs the slowest pole (~0.01)
  }
}

TEST(ClosedLoop, AnalyticJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(17);
  for (const Case& k : kLoops)
    for (GimbalMode m : {GimbalMode::Free, GimbalMode::StuckPos, GimbalMode::StuckNeg}) {
      ClosedLoopVehicle v = makeVehicle(k);
      v.setMode(static_cast<int>(m));
      Eigen::VectorXd y = randomState(v.size(), rng);
      Eigen::MatrixXd J;
      v.jacobian(kT, y.data(), J);
      expectJacobiansAgree(J, finiteDifferenceJacobian(v, kT, y, 1e-4));
    }
}

TEST(ClosedLoop, NonlinearAeroJacobianMatchesFiniteDifferences) {
  // C_N = C_Nalpha alpha (1 + 3 |alpha|) and a CP moving aft with alpha: bilinear table on 1 deg cells.
  std::vector<double> ts = {0, 100}, as;
  for (int i = 0; i <= 20; ++i) as.push_back(i * M_PI / 180);
  Eigen::MatrixXd cn(2, as.size()), xcp(2, as.size());
  for (std::size_t j = 0; j < as.size(); ++j)
    for (int i = 0; i < 2; ++i) cn(i, j) = 4.5 * as[j] * (1 + 3 * as[j]) * (1 + 0.1 * i), xcp(i, j) = 45 - 40 * as[j];
  AeroConfig aero;
  aero.nonlinear = true;
  aero.table = AeroTable2D(ts, as, cn, xcp);
  for (double phi : {3.5, -4.5}) {
    ClosedLoopVehicle v = makeVehicle({}, {}, aero);
    v.setMode(3);  // free gimbal, table aero
    ASSERT_TRUE(v.aeroTableActive());
    std::mt19937_64 rng(3);
    Eigen::VectorXd y = randomState(v.size(), rng, 1e-4);
    y(kPhi) = phi * M_PI / 180 - 0.02;  // alpha mid-cell (alpha_w = 0.02)
    Eigen::MatrixXd J;
    v.jacobian(kT, y.data(), J);
    // Step 1e-6: alpha stays inside its cell, where the aero is quadratic in alpha (exact FD).
    expectJacobiansAgree(J, finiteDifferenceJacobian(v, kT, y, 1e-6));
    // The table path differs from the linear one: the phi column carries dC_N/dalpha.
    v.setMode(0);
    Eigen::MatrixXd Jlin;
    v.jacobian(kT, y.data(), Jlin);
    EXPECT_GT((J - Jlin).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(ClosedLoop, CascadePathsAgreeWithLU) {
  std::mt19937_64 rng(23);
  const Section2 c = synthetic(2e4);
  const double B_a = LinearBlock(makeF_a(test::syntheticFilters()).realizeFactored()).stateSpace().B(0);
  for (const Case& base : kLoops)
    for (GimbalMode m : {GimbalMode::Free, GimbalMode::StuckPos, GimbalMode::StuckNeg})
      for (int trial = 0; trial < 20; ++trial) {
        Case k = base;
        ClosedLoopVehicle lu = makeVehicle(k);
        k.accel = AccelMethod::CascadeExact;
        ClosedLoopVehicle ex = makeVehicle(k);
        k.accel = AccelMethod::CascadeTables;
        ClosedLoopVehicle tb = makeVehicle(k);
        for (auto* v : {&lu, &ex, &tb}) v->setMode(static_cast<int>(m));
        Eigen::VectorXd y = randomState(lu.size(), rng);
        if (m != GimbalMode::Free) y(kBeta) = stopSide(m) * kBetaMax, y(kDof + kBeta) = 0;
        const Eigen::VectorXd a = rhs(lu, kT, y), b = rhs(ex, kT, y), t = rhs(tb, kT, y);
        EXPECT_EQ((b - t).cwiseAbs().maxCoeff(), 0.0);  // one node: the table set is the exact set
        // q'' rows: the componentwise scale of test_cascade.cpp (Higham Thm 7.4), 1e-12 of it.
        const Outputs o = lu.outputs(kT, y.data());
        const MassSystem s = assembleMassSystem(c, y.head<kDof>(), y.segment<kDof>(kDof), o.beta_A, o.alpha,
                                                linearRigidAero(c, o.alpha), m, kBetaMax);
        const Vec9 qdd = a.segment<kDof>(kDof);
        const Vec9 scale = s.M.inverse().cwiseAbs() * (s.M.cwiseAbs() * qdd.cwiseAbs() + s.f.cwiseAbs());
        for (int i = 0; i < kDof; ++i) ASSERT_LE(std::abs(a(kDof + i) - b(kDof + i)), 1e-12 * scale(i)) << i;
        // The accelerometer filter sees q'' through y''(x_a); every other state derivative is
        // computed from the state alone and must agree exactly (printed Option 2 also via Y'').
        const double acc_scale = scale(kY) + std::abs(c.l_a) * scale(kPhi) + c.Y_a.cwiseAbs().dot(scale.segment<3>(kEta));
        for (int i = 0; i < kDof; ++i) EXPECT_EQ(a(i), b(i));
        for (int i = 2 * kDof; i < lu.size(); ++i) {
          const bool via_qdd = i == lu.layout().accel || (k.printed && i >= lu.layout().actuator);
          if (!via_qdd) EXPECT_EQ(a(i), b(i)) << lu.stateNames()[i];
          else EXPECT_LE(std::abs(a(i) - b(i)), 1e-12 * (std::abs(B_a) * acc_scale + 1e-3 * scale(kY))) << lu.stateNames()[i];
        }
      }
}

// Frozen coefficients and constant wind: y' = J y + b exactly, y(t) = exp-solution. Classical RK4
// of the model converges to it at 4th order: the error ratio for h and h/2 must be near 16 (12..20),
// which fails if rhs and (J, b) disagree anywhere (the ratio would tend to 1).
TEST(ClosedLoop, FrozenLoopMatchesMatrixExponential) {
  std::mt19937_64 rng(29);
  for (const Case& k : kLoops) {
    ClosedLoopVehicle v = makeVehicle(k);
    Eigen::VectorXd y0 = randomState(v.size(), rng);
    const Linearization L = v.linearize(kT, y0.data());
    const double T = 0.5;
    const Eigen::VectorXd exact = affineSolution(L.J, L.b, y0, T);
    // The model is autonomous here (constant tables and wind); integrate in t from 0.
    const Eigen::VectorXd y1 = rk4(v, y0, T, 250), y2 = rk4(v, y0, T, 500);
    const double e1 = (y1 - exact).cwiseAbs().maxCoeff(), e2 = (y2 - exact).cwiseAbs().maxCoeff();
    const double ratio = e1 / e2;
    EXPECT_GT(ratio, 12) << "option " << int(k.option) << " notch " << int(k.notch) << " e1 " << e1 << " e2 " << e2;
    EXPECT_LT(ratio, 20) << "option " << int(k.option) << " notch " << int(k.notch) << " e1 " << e1 << " e2 " << e2;
    // Richardson: removing the h^4 term leaves O(h^5), at least 10x below the h/2 error.
    const double e_rich = (y2 + (y2 - y1) / 15 - exact).cwiseAbs().maxCoeff();
    EXPECT_LT(e_rich, 0.1 * e2) << e_rich;
  }
}

// ----- gimbal stop and aero modes (notes §5, E26) -------------------------------------------------

namespace {

// Sets the actuator states to the trim for output beta_A (DC gain K_A: input beta_A/K_A).
void setActuatorOutput(const ClosedLoopVehicle& v, Eigen::VectorXd& y, double beta_A) {
  const Eigen::VectorXd x = steadyState(makeActuator().realizeFactored(), beta_A / actuatorK_A);
  y.segment(v.layout().actuator, x.size()) = x;
}

// Free gimbal acceleration by an independent LU solve at beta = s beta_max, beta' = 0.
double independentFreeBetaDdot(ClosedLoopVehicle& v, const Eigen::VectorXd& y, int s) {
  const Section2 c = synthetic(2e4);
  Vec9 q = y.head<kDof>(), qd = y.segment<kDof>(kDof);
  q(kBeta) = s * kBetaMax, qd(kBeta) = 0;
  const Outputs o = v.outputs(kT, y.data());
  const double alpha = angleOfAttack(c, q, qd, 0.02, 1.0);
  return solveAccelerations(assembleMassSystem(c, q, qd, o.beta_A, alpha, linearRigidAero(c, alpha),
                                               GimbalMode::Free, kBetaMax))(kBeta);
}

Eigen::VectorXd contactState(const ClosedLoopVehicle& v, int s, double beta_A) {
  std::mt19937_64 rng(41);
  Eigen::VectorXd y = randomState(v.size(), rng, 1e-3);
  y(kBeta) = s * kBetaMax * (1 + 1e-9), y(kDof + kBeta) = s * 0.3;
  setActuatorOutput(v, y, beta_A);
  return y;
}

}  // namespace

TEST(GimbalStop, ContactSticksOrGrazesBySignOfFreeAcceleration) {
  for (int s : {+1, -1})
    for (double pull : {2.0, -2.0}) {  // actuator beyond the stop (stick) or well inside (graze)
      ClosedLoopVehicle v = makeVehicle({});
      Eigen::VectorXd y = contactState(v, s, s * pull * kBetaMax);
      ASSERT_EQ(v.numWitnesses(), 2);
      double g[2];
      v.witnesses(kT, y.data(), g);
      EXPECT_EQ(g[0] > 0, s > 0);  // beta - beta_max
      EXPECT_EQ(g[1] < 0, s < 0);  // beta + beta_max
      const int i = s > 0 ? 0 : 1;
      EventRecord ev;
      EXPECT_FALSE(v.handleWitness(kT, y, i, -v.witnessDirection(i), ev));  // wrong direction: no event
      const Eigen::VectorXd before = y;
      ASSERT_TRUE(v.handleWitness(kT, y, i, v.witnessDirection(i), ev));
      EXPECT_EQ(y(kBeta), s * kBetaMax);  // exact reset
      EXPECT_EQ(y(kDof + kBeta), 0.0);
      EXPECT_EQ(ev.y_before, before);
      EXPECT_EQ(ev.y_after, y);
      // Seed law: the other rates are untouched.
      EXPECT_EQ(y.segment<8>(kDof + 1), before.segment<8>(kDof + 1));
      const double bdd = independentFreeBetaDdot(v, y, s);
      EXPECT_NEAR(ev.detail, bdd, 1e-12 * std::abs(bdd));
      const bool stick = pull > 0;
      EXPECT_EQ(s * bdd > 0, stick);
      EXPECT_EQ(ev.kind, stick ? (s > 0 ? "stick_pos" : "stick_neg") : "graze");
      EXPECT_EQ(v.mode(), stick ? s : 0);
      EXPECT_FALSE(v.checkModeExit(kT, y, ev));  // the decision is final at this state
    }
}

TEST(GimbalStop, StuckDynamicsAreTheLockedSystem) {
  ClosedLoopVehicle v = makeVehicle({});
  Eigen::VectorXd y = contactState(v, +1, 2 * kBetaMax);
  EventRecord ev;
  ASSERT_TRUE(v.handleWitness(kT, y, 0, +1, ev));
  ASSERT_EQ(v.gimbalMode(), GimbalMode::StuckPos);
  const Eigen::VectorXd yd = rhs(v, kT, y);
  EXPECT_EQ(yd(kBeta), 0.0);
  EXPECT_EQ(yd(kDof + kBeta), 0.0);
  const Section2 c = synthetic(2e4);
  const Outputs o = v.outputs(kT, y.data());
  const Vec9 locked = solveAccelerations(assembleMassSystem(c, y.head<kDof>(), y.segment<kDof>(kDof), o.beta_A,
                                                            o.alpha, linearRigidAero(c, o.alpha),
                                                            GimbalMode::StuckPos, kBetaMax));
  for (int i = 0; i < kDof; ++i) EXPECT_NEAR(yd(kDof + i), locked(i), 1e-13 * (std::abs(locked(i)) + 1)) << i;
  EXPECT_EQ(o.gimbal_mode, 1);
  EXPECT_GT(o.beta_dd_free, 0);
}

TEST(GimbalStop, ReleaseWhenTheStopWouldHaveToPull) {
  for (double eps : {0.0, 50.0}) {
    StopConfig stop;
    stop.release_eps = eps;
    ClosedLoopVehicle v = makeVehicle({}, stop);
    Eigen::VectorXd y = contactState(v, -1, -2 * kBetaMax);
    EventRecord ev;
    ASSERT_TRUE(v.handleWitness(kT, y, 1, -1, ev));
    ASSERT_EQ(v.gimbalMode(), GimbalMode::StuckNeg);
    ASSERT_EQ(v.numWitnesses(), 1);
    EXPECT_EQ(v.witnessDirection(0), -1);
    double g;
    v.witnesses(kT, y.data(), &g);
    EXPECT_GT(g, 0);  // s beta''_free + eps > 0 while the actuator pushes into the stop
    // Actuator just inside the stop: s beta''_free ~ -N_E 0.05 beta_max + the other terms, small
    // and negative; the release threshold eps decides.
    setActuatorOutput(v, y, -0.95 * kBetaMax);
    v.witnesses(kT, y.data(), &g);
    const double bdd = independentFreeBetaDdot(v, y, -1);
    EXPECT_NEAR(g, -bdd + eps, 1e-12 * std::abs(bdd) + 1e-12);
    ASSERT_LT(-bdd, 0);
    ASSERT_GT(-bdd, -50);  // so that eps = 50 holds the engine on the stop
    EXPECT_EQ(v.checkModeExit(kT, y, ev), eps == 0);
    if (eps == 0) {
      EXPECT_EQ(ev.kind, "release");
      EXPECT_EQ(v.gimbalMode(), GimbalMode::Free);
      EXPECT_EQ(y, ev.y_before);  // no reset on release
      EXPECT_FALSE(v.checkModeExit(kT, y, ev));
    } else {
      ASSERT_TRUE(v.handleWitness(kT, y, 0, -1, ev));  // the witness itself always releases
      EXPECT_EQ(ev.kind, "release");
      EXPECT_EQ(v.mode(), 0);
    }
  }
}

// A dense output (ARKODE's Lagrange interpolant: weights that sum to 1 only to rounding) can hand
// the release a stuck state one ulp past the stop. The release restores the stuck state exactly, so
// the mode-exit check does not read it as a new contact (a spurious graze at every release).
TEST(GimbalStop, ReleaseFromARoundedStuckStateIsNoContact) {
  ClosedLoopVehicle v = makeVehicle({});
  Eigen::VectorXd y = contactState(v, -1, -2 * kBetaMax);
  EventRecord ev;
  ASSERT_TRUE(v.handleWitness(kT, y, 1, -1, ev));
  setActuatorOutput(v, y, -0.95 * kBetaMax);  // the engine is pulled off the stop: release
  y(kBeta) = std::nextafter(-kBetaMax, -1.0);
  y(kDof + kBeta) = 1e-300;
  ASSERT_TRUE(v.handleWitness(kT, y, 0, -1, ev));
  EXPECT_EQ(ev.kind, "release");
  EXPECT_EQ(y(kBeta), -kBetaMax);
  EXPECT_EQ(y(kDof + kBeta), 0.0);
  EXPECT_FALSE(v.checkModeExit(kT, y, ev));
  EXPECT_EQ(v.gimbalMode(), GimbalMode::Free);
}

TEST(GimbalStop, MomentumLawKeepsTheNonBetaMomenta) {
  StopConfig stop;
  stop.impact = ImpactLaw::Momentum;
  ClosedLoopVehicle v = makeVehicle({}, stop);
  Eigen::VectorXd y = contactState(v, +1, 2 * kBetaMax);
  const Eigen::VectorXd before = y;
  EventRecord ev;
  ASSERT_TRUE(v.handleWitness(kT, y, 0, +1, ev));
  EXPECT_EQ(y(kDof + kBeta), 0.0);
  const Section2 c = synthetic(2e4);
  const Mat9 KE = scaledMassMatrix(
      c, assembleMassSystem(c, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, GimbalMode::Free, kBetaMax).M);
  const Vec9 p0 = KE * before.segment<kDof>(kDof), p1 = KE * y.segment<kDof>(kDof);
  const Vec9 scale = KE.cwiseAbs() * before.segment<kDof>(kDof).cwiseAbs();
  for (int k = 1; k < kDof; ++k) EXPECT_NEAR(p1(k), p0(k), 1e-13 * scale(k)) << k;  // a few ulps of the sums
  // The reaction on the vehicle is real: the rigid rates change (unlike the seed law).
  EXPECT_GT(std::abs(y(kDof + kPhi) - before(kDof + kPhi)), 1e-6);
}

TEST(GimbalStop, DrivenIntoTheStopSticksAndReleases) {
  for (ImpactLaw law : {ImpactLaw::Seed, ImpactLaw::Momentum}) {
    StopConfig stop;
    stop.impact = law;
    Case k;
    k.q = 3.5e4;
    k.alpha_w = 0.05;
    ClosedLoopVehicle v = makeVehicle(k, stop);
    Eigen::VectorXd y0 = Eigen::VectorXd::Zero(v.size());
    y0(kPhi) = 0.15;
    const HybridRun run = runHybrid(v, y0, 4.0, 2e-3);
    int sticks = 0, releases = 0;
    for (const EventRecord& ev : run.events) {
      const int s = ev.mode_before != 0 ? ev.mode_before : (ev.y_after(kBeta) > 0 ? 1 : -1);
      if (ev.kind.rfind("stick", 0) == 0) {
        ++sticks;
        EXPECT_EQ(std::abs(ev.y_after(kBeta)), kBetaMax);
        EXPECT_EQ(ev.y_after(kDof + kBeta), 0.0);
        EXPECT_GT(s * ev.detail, 0);
        EXPECT_GT(s * ev.y_before(kDof + kBeta), 0);  // arrived moving outward
      } else if (ev.kind == "release") {
        ++releases;
        // Located to 1e-13 s: beta''_free ~ 0 (its rate is ~1e3 rad/s^3).
        EXPECT_LE(s * ev.detail, 0);
        EXPECT_LT(std::abs(ev.detail), 1e-6);
        EXPECT_EQ(ev.y_after, ev.y_before);
      }
    }
    EXPECT_GE(sticks, 1);
    EXPECT_GE(releases, 1);
    EXPECT_TRUE(run.stuck_exact);
    EXPECT_LE(run.max_abs_beta, kBetaMax * (1 + 1e-9));
    EXPECT_EQ(v.gimbalMode(), GimbalMode::Free);  // recovers: B_r beta_max beats the aero moment
  }
}

TEST(GimbalStop, Clamp1967RuleClampsAfterTheStep) {
  StopConfig stop;
  stop.rule = StopRule::clamp1967;
  ClosedLoopVehicle v = makeVehicle({}, stop);
  EXPECT_EQ(v.numWitnesses(), 0);  // free equations throughout
  Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
  y(kBeta) = -1.2 * kBetaMax, y(kDof + kBeta) = -0.4;
  EXPECT_TRUE(v.postStep(kT, y));
  EXPECT_EQ(y(kBeta), -kBetaMax);
  EXPECT_EQ(y(kDof + kBeta), 0.0);
  y(kDof + kBeta) = 0.1;
  EXPECT_FALSE(v.postStep(kT, y));  // |beta| = beta_max is not beyond
  ClosedLoopVehicle w = makeVehicle({});
  y(kBeta) = 2 * kBetaMax;
  EXPECT_FALSE(w.postStep(kT, y));  // the event rule never clamps
}

TEST(NonlinearAero, SwitchWithHysteresis) {
  std::vector<double> as = {0, 0.05, 0.3};
  Eigen::MatrixXd cn(1, 3), xcp(1, 3);
  cn << 0, 4.5 * 0.05 * 1.2, 4.5 * 0.3 * 1.3;  // first cell: 1.2 C_Nalpha alpha
  xcp << 45, 45, 40;
  AeroConfig aero;
  aero.nonlinear = true;
  aero.table = AeroTable2D({0}, as, cn, xcp);
  StopConfig stop;
  stop.enabled = false;
  ClosedLoopVehicle v = makeVehicle({}, stop, aero);
  ASSERT_EQ(v.numWitnesses(), 1);
  EXPECT_EQ(v.witnessDirection(0), +1);
  const double deg = M_PI / 180;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
  auto setAlpha = [&](double a) { y(kPhi) = a - 0.02; };  // alpha = phi + alpha_w at Y' = 0
  setAlpha(-2.5 * deg);
  double g;
  v.witnesses(kT, y.data(), &g);
  EXPECT_NEAR(g, 0.5 * deg, 1e-15);
  EventRecord ev;
  ASSERT_TRUE(v.handleWitness(kT, y, 0, +1, ev));
  EXPECT_EQ(ev.kind, "aero_switch");
  EXPECT_TRUE(v.aeroTableActive());
  EXPECT_EQ(v.mode(), 3);
  EXPECT_EQ(v.witnessDirection(0), -1);
  // The table is used: the rigid aero is q S_A C_N(alpha)/m and -q S_A C_N (x_cg - x_cp)/I with
  // C_N odd in alpha, here 1.2 times the linear values.
  const Section2 c = synthetic(2e4);
  const double a = -2.5 * deg;
  const Outputs o = v.outputs(kT, y.data());
  ASSERT_NEAR(o.alpha, a, 1e-16);
  const RigidAero lin = linearRigidAero(c, a), tab{1.2 * lin.Y, 1.2 * lin.phi};
  const Vec9 q = y.head<kDof>(), qd = y.segment<kDof>(kDof);
  const Vec9 expect = solveAccelerations(assembleMassSystem(c, q, qd, o.beta_A, a, tab, GimbalMode::Free, kBetaMax));
  const Vec9 got = rhs(v, kT, y).segment<kDof>(kDof);
  EXPECT_LT((got - expect).cwiseAbs().maxCoeff(), 1e-13 * expect.cwiseAbs().maxCoeff());
  setAlpha(1.95 * deg);
  EXPECT_FALSE(v.checkModeExit(kT, y, ev));  // inside the hysteresis band
  setAlpha(1.85 * deg);
  EXPECT_TRUE(v.checkModeExit(kT, y, ev));
  EXPECT_FALSE(v.aeroTableActive());
  EXPECT_NEAR(ev.detail, 1.85 * deg, 1e-15);
}
