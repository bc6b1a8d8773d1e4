// The Appendix B cascade (closed-form K, C, Q) must equal the LU solve of M q'' = f.
#include <gtest/gtest.h>

#include "lvsim/model/cascade.hpp"
#include "support/closed_loop_vehicle.hpp"
#include "support/accuracy.hpp"
#include "support/random_point.hpp"

using namespace lvsim;

namespace {

constexpr double kBetaMax = 5.15 * M_PI / 180.0;


void expectCascadeEqualsLU(const PhysicalPoint& p, Variant variant, GimbalMode mode, std::mt19937_64& rng) {
  const Section2 c = computeSection2(p, variant);
  const CascadeCoefficients k = computeCascade(c, mode != GimbalMode::Free);
  Vec9 q = test::randomVec9(rng, 0.05), qd = test::randomVec9(rng, 0.05);
  if (mode != GimbalMode::Free) q(kBeta) = stopSide(mode) * kBetaMax, qd(kBeta) = 0;
  const double beta_A = 0.03, alpha = angleOfAttack(c, q, qd, 0.01, 1.0);
  const RigidAero aero = linearRigidAero(c, alpha);
  const MassSystem sys = assembleMassSystem(c, q, qd, beta_A, alpha, aero, mode, kBetaMax);
  const Vec9 a_lu = solveAccelerations(sys);
  const Vec9 a_cas = cascadeAccelerations(k, c, q, qd, beta_A, alpha, aero, mode, kBetaMax);
  const Vec9 scale = test::solutionScale(sys, a_lu);
  for (int i = 0; i < kDof; ++i)
    ASSERT_LE(std::abs(a_cas(i) - a_lu(i)), 1e-12 * scale(i)) << "dof " << i << " t " << p.t << " cond(A_se) " << k.cond_A_se;
  const Sensors s1 = sensorSignals(c, q, qd, a_lu, alpha), s2 = cascadeSensors(k, c, q, qd, a_lu, alpha);
  EXPECT_NEAR(s1.accel, s2.accel, 1e-12 * (std::abs(s1.accel) + 1));
  EXPECT_NEAR(s1.phi_i, s2.phi_i, 1e-15);
  EXPECT_NEAR(s1.rate, s2.rate, 1e-15);
}

}  // namespace

TEST(Cascade, EqualsMassMatrixSolveAtRandomStates) {
  std::mt19937_64 rng(20261214);
  for (int n = 0; n < 1000; ++n) {
    const PhysicalPoint p = test::randomPhysicalPoint(rng);
    for (Variant v : {Variant::Resolved, Variant::Literal1967})
      for (GimbalMode m : {GimbalMode::Free, GimbalMode::StuckPos, GimbalMode::StuckNeg})
        expectCascadeEqualsLU(p, v, m, rng);
  }
}

TEST(Cascade, LockedSetMatchesNotesSpecialValues) {
  std::mt19937_64 rng(7);
  const Section2 c = computeSection2(test::randomPhysicalPoint(rng), Variant::Resolved);
  const CascadeCoefficients k = computeCascade(c, true);
  for (int n = 86; n <= 104; ++n) EXPECT_EQ(k.K[n], 0.0) << n;
  EXPECT_EQ(k.K[105], 1.0);
  EXPECT_EQ(k.K[123], 1.0);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(k.K[127 + j], c.Nbar_rl(j));
    EXPECT_EQ(k.K[134 + j], c.Nbar_tl(j));
    EXPECT_EQ(k.K[111 + j], c.Ubar_sl(j));
  }
}

TEST(Cascade, SingularSloshPivotIsReported) {
  std::mt19937_64 rng(3);
  PhysicalPoint p = test::randomPhysicalPoint(rng);
  p.Y_s.col(1) = p.Y_s.col(0);  // two tanks at the same station: A_se rank-deficient
  p.x_s(1) = p.x_s(0);
  EXPECT_THROW(computeCascade(computeSection2(p, Variant::Resolved), false), std::domain_error);
}

// The cascade's check points (cascadeConditioning): both gimbal states at every node and at every
// midpoint, in time order, each with computeCascade's cond(A_se) or its error; the exact RKG path
// refuses the table at the first failed point.
TEST(Cascade, ConditioningIsCheckedAtNodesAndMidpoints) {
  std::mt19937_64 rng(11);
  std::vector<Section2> nodes;
  for (int n = 0; n < 3; ++n) nodes.push_back(computeSection2(test::randomPhysicalPoint(rng), Variant::Resolved));
  PhysicalPoint bad = test::randomPhysicalPoint(rng);
  bad.Y_s.col(1) = bad.Y_s.col(0);  // two tanks at one station: A_se singular at the last node
  bad.x_s(1) = bad.x_s(0);
  nodes.back() = computeSection2(bad, Variant::Resolved);
  const CoefficientTable table({0.0, 10.0, 20.0}, nodes);
  const std::vector<CascadeCheckPoint> points = cascadeConditioning(table);
  const double times[] = {0, 5, 10, 15, 20};
  ASSERT_EQ(points.size(), 10u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CascadeCheckPoint& p = points[i];
    EXPECT_EQ(p.t, times[i / 2]);
    EXPECT_EQ(p.midpoint, i / 2 % 2 == 1);
    EXPECT_EQ(p.locked, i % 2 == 1);
    Section2 c;
    table.evaluate(p.t, c);
    std::string error;
    double cond = 0;
    try {
      cond = computeCascade(c, p.locked).cond_A_se;
    } catch (const std::domain_error& e) {
      error = e.what();
    }
    EXPECT_EQ(p.error, error) << p.t;
    if (error.empty()) {
      EXPECT_EQ(p.cond_A_se, cond) << p.t;
    }
  }
  EXPECT_TRUE(points[0].error.empty());
  EXPECT_NE(points[8].error.find("t = 20"), std::string::npos) << points[8].error;

  std::string first;
  for (const CascadeCheckPoint& p : points)
    if (first.empty()) first = p.error;
  ControlConfig control;
  control.filters = test::syntheticFilters();
  ClosedLoopOptions exact;
  exact.accel = AccelMethod::CascadeExact;
  try {
    ClosedLoopVehicle(table, control, {}, {}, Table1D(), exact);
    ADD_FAILURE() << "the exact cascade accepted a singular node";
  } catch (const std::domain_error& e) {
    EXPECT_EQ(std::string(e.what()), first);
  }
  EXPECT_NO_THROW(ClosedLoopVehicle(table, control, {}, {}, Table1D()));  // the LU path needs no cascade
}
