// The shipped reference vehicle, "Saturn V class (AS-506 based)": the Data Program output against
// the published AS-506 anchor values (saturn-v-as506-data.md; tolerances are the issue's).
#include <gtest/gtest.h>

#include <random>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"
#include "support/accuracy.hpp"
#include "support/dense_modes.hpp"
#include "support/random_point.hpp"

using namespace lvsim;

namespace {

const DataProgramResult& result() {
  static const DataProgramResult r =
      runDataProgram(readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml"), Variant::Resolved);
  return r;
}

const PhysicalPoint& at(double t) {
  const auto& pts = result().points;
  for (const PhysicalPoint& p : pts)
    if (std::abs(p.t - t) < 1e-9) return p;
  throw std::runtime_error("no node at t = " + std::to_string(t));
}

double hz(double omega) { return omega / (2 * M_PI); }

}  // namespace

TEST(SaturnV, MassPropertiesThroughPublishedEndPoints) {
  EXPECT_NEAR(at(0.3).m, 2899008.0, 0.001 * 2899008.0);
  EXPECT_NEAR(at(161.63).m, 827292.0, 0.001 * 827292.0);
  EXPECT_NEAR(at(0.3).I, 9.143e8, 0.01 * 9.143e8);
  EXPECT_NEAR(at(161.63).I, 4.405e8, 0.01 * 4.405e8);
  EXPECT_NEAR(at(0.3).x_cg, 27.74, 0.2);
  EXPECT_NEAR(at(161.63).x_cg, 43.91, 0.2);
}

TEST(SaturnV, TrajectoryAnchors) {
  const PhysicalPoint* qmax = &result().points.front();
  double t_mach1 = -1;
  for (const PhysicalPoint& p : result().points) {
    if (p.q > qmax->q) qmax = &p;
    if (t_mach1 < 0 && p.mach >= 1.0) t_mach1 = p.t;
  }
  EXPECT_NEAR(qmax->q, 35.2e3, 0.02 * 35.2e3);
  EXPECT_NEAR(qmax->t, 83.0, 1.0);
  EXPECT_NEAR(t_mach1, 66.3, 1.0);
  EXPECT_NEAR(at(83.0).V, 503.9, 0.01 * 503.9);
}

TEST(SaturnV, BendingAndSloshFrequencies) {
  const auto& pts = result().points;
  const double f1_0 = hz(pts.front().omega_b(0));
  EXPECT_GE(f1_0, 0.9);
  EXPECT_LE(f1_0, 1.1);
  EXPECT_GT(hz(pts.back().omega_b(0)), f1_0);  // rises as propellant burns
  for (const PhysicalPoint& p : pts) {
    // Ratios documented in docs/saturn-v-reference.md: below the uniform-beam bounds 2.76 and 5.40
    // at liftoff; f3/f1 grows late in the burn as the S-IC empties.
    EXPECT_GT(p.omega_b(1) / p.omega_b(0), 1.8) << p.t;
    EXPECT_LT(p.omega_b(1) / p.omega_b(0), 2.76) << p.t;
    EXPECT_GT(p.omega_b(2) / p.omega_b(0), 3.0) << p.t;
    EXPECT_LT(p.omega_b(2) / p.omega_b(0), 6.0) << p.t;
    // Slosh in 0.3-0.6 Hz through max q and beyond (to 115 s). Later the S-IC tanks empty (their
    // frequencies fall with the liquid height) and tank 3 rises with the 3.9 g axial acceleration.
    if (p.t <= 115.0)
      for (int j = 0; j < 3; ++j) {
        EXPECT_GE(hz(p.omega_s(j)), 0.3) << p.t << " tank " << j + 1;
        EXPECT_LE(hz(p.omega_s(j)), 0.6) << p.t << " tank " << j + 1;
      }
  }
}

TEST(SaturnV, AerodynamicallyUnstableNearMaxQ) {
  for (double t : {75.0, 83.0, 90.0}) {
    EXPECT_GT(at(t).x_cp, at(t).x_cg) << t;
    const std::size_t n = static_cast<std::size_t>(&at(t) - result().points.data());
    EXPECT_LT(result().coefficients[n].A_r, 0.0) << t;
  }
}

TEST(SaturnV, CascadeEqualsMassMatrixAtEveryNode) {
  const DataProgramResult& r = result();
  std::mt19937_64 rng(506);
  constexpr double kBetaMax = 5.15 * M_PI / 180.0;
  for (std::size_t n = 0; n < r.coefficients.size(); ++n) {
    const Section2& c = r.coefficients[n];
    EXPECT_TRUE(r.diagnostics[n].cholesky_ok);
    for (GimbalMode mode : {GimbalMode::Free, GimbalMode::StuckPos}) {
      Vec9 q = test::randomVec9(rng, 0.05), qd = test::randomVec9(rng, 0.05);
      if (mode != GimbalMode::Free) q(kBeta) = kBetaMax, qd(kBeta) = 0;
      const double alpha = angleOfAttack(c, q, qd, 0.02, 1.0);
      const RigidAero aero = linearRigidAero(c, alpha);
      const MassSystem sys = assembleMassSystem(c, q, qd, 0.01, alpha, aero, mode, kBetaMax);
      const Vec9 a = solveAccelerations(sys);
      const Vec9 b = cascadeAccelerations(mode == GimbalMode::Free ? r.cascade_free[n] : r.cascade_locked[n], c, q,
                                          qd, 0.01, alpha, aero, mode, kBetaMax);
      const Vec9 scale = test::solutionScale(sys, a);
      for (int i = 0; i < kDof; ++i) ASSERT_LE(std::abs(a(i) - b(i)), 1e-12 * scale(i)) << "t " << c.t << " dof " << i;
    }
  }
}

// The reference vehicle's beam models (120 elements, full tanks, mid-flight, burnout): the
// shift-invert Lanczos modes equal a dense long-double decomposition to 1e-12.
TEST(SaturnV, LanczosModesEqualDenseLongDoubleModes) {
  const VehicleDescription v = readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml");
  for (double t : {v.nodes.front(), v.nodes[v.nodes.size() / 2], v.nodes.back()})
    test::expectModesMatchDenseLongDouble(beamModelAt(v, t), v.bending.elements, "t = " + std::to_string(t));
}
