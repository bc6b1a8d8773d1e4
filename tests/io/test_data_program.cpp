// The Data Program on the synthetic test vehicle: cascade = LU at every node, D*M SPD, and the
// aero integrals against closed forms.
#include <gtest/gtest.h>

#include <random>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"
#include "support/accuracy.hpp"
#include "support/random_point.hpp"

using namespace lvsim;

namespace {

const std::string kVehicle = std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml";
constexpr double kBetaMax = 5.15 * M_PI / 180.0;


}  // namespace

TEST(DataProgram, CascadeEqualsMassMatrixAtEveryNode) {
  const DataProgramResult r = runDataProgram(readVehicleToml(kVehicle), Variant::Resolved);
  ASSERT_EQ(r.coefficients.size(), 11u);
  std::mt19937_64 rng(5);
  int states = 0;
  for (std::size_t n = 0; n < r.coefficients.size(); ++n) {
    const Section2& c = r.coefficients[n];
    for (int k = 0; k < 100; ++k, ++states)
      for (GimbalMode mode : {GimbalMode::Free, GimbalMode::StuckPos, GimbalMode::StuckNeg}) {
        Vec9 q = test::randomVec9(rng, 0.05), qd = test::randomVec9(rng, 0.05);
        if (mode != GimbalMode::Free) q(kBeta) = stopSide(mode) * kBetaMax, qd(kBeta) = 0;
        const double alpha = angleOfAttack(c, q, qd, 0.02, 1.0);
        const RigidAero aero = linearRigidAero(c, alpha);
        const MassSystem sys = assembleMassSystem(c, q, qd, 0.01, alpha, aero, mode, kBetaMax);
        const Vec9 a = solveAccelerations(sys);
        const auto& K = mode == GimbalMode::Free ? r.cascade_free[n] : r.cascade_locked[n];
        const Vec9 b = cascadeAccelerations(K, c, q, qd, 0.01, alpha, aero, mode, kBetaMax);
        const Vec9 scale = test::solutionScale(sys, a);
        for (int i = 0; i < kDof; ++i) ASSERT_LE(std::abs(a(i) - b(i)), 1e-12 * scale(i)) << "node " << n << " dof " << i;
      }
  }
  EXPECT_GE(states, 1000);
}

TEST(DataProgram, KineticEnergyMatrixIsSymmetricPositiveDefiniteAtEveryNode) {
  const DataProgramResult r = runDataProgram(readVehicleToml(kVehicle), Variant::Resolved);
  for (const NodeDiagnostics& d : r.diagnostics) {
    EXPECT_LE(d.asymmetry, 1e-14);  // products of the same inputs in another order
    EXPECT_TRUE(d.cholesky_ok);
    EXPECT_GT(d.det_M, 0);
    EXPECT_LT(d.cond_A_se_free, 1e6);
  }
}

TEST(DataProgram, BendingModesRiseAsPropellantDrains) {
  const DataProgramResult r = runDataProgram(readVehicleToml(kVehicle), Variant::Resolved);
  for (std::size_t n = 1; n < r.points.size(); ++n) EXPECT_GT(r.points[n].omega_b(0), r.points[n - 1].omega_b(0));
}

namespace {
// Polynomials as ascending coefficient vectors, for exact closed-form integrals.
using Poly = std::vector<double>;
Poly mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
Poly deriv(const Poly& a) {
  Poly d;
  for (std::size_t i = 1; i < a.size(); ++i) d.push_back(i * a[i]);
  return d.empty() ? Poly{0.0} : d;
}
double eval(const Poly& a, double x) {
  double s = 0;
  for (std::size_t i = a.size(); i-- > 0;) s = s * x + a[i];
  return s;
}
double integral(const Poly& a, double lo, double hi) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * (std::pow(hi, i + 1) - std::pow(lo, i + 1)) / (i + 1);
  return s;
}
}  // namespace

TEST(DataProgram, AeroIntegralsOfUniformDistributionMatchClosedForms) {
  // Cubic mode shapes are reproduced exactly by the cubic Hermite stations; the integrands are
  // polynomials of degree <= 6, integrated exactly by the 5-point Gauss rule: rounding only.
  const double L = 100, c0 = 0.04, x_cg = 40;
  const Poly shapes[3] = {{1, -0.03, 0.0004, -0.000002}, {-0.5, 0.02, 0.0001, 0.0000012}, {0.3, 0.01, -0.0005, 0.000004}};
  ModeShapeSet m;
  for (int s = 0; s <= 10; ++s) m.x.push_back(L * s / 10.0);
  for (int i = 0; i < 3; ++i)
    for (double x : m.x) m.Y[i].push_back(eval(shapes[i], x)), m.Yp[i].push_back(eval(deriv(shapes[i]), x));
  PhysicalPoint p;
  aeroIntegrals({0, 35, L}, {c0, c0, c0}, x_cg, m, p);
  const Poly lever{-x_cg, 1};
  for (int i = 0; i < 3; ++i) {
    const Poly Yi = shapes[i], Ypi = deriv(shapes[i]);
    auto tol = [](double v) { return 1e-12 * std::max(1.0, std::abs(v)); };
    EXPECT_NEAR(p.C_Nbl(i), c0 * integral(Ypi, 0, L), tol(p.C_Nbl(i)));
    EXPECT_NEAR(p.C_mbl(i), c0 * integral(mul(lever, Ypi), 0, L), tol(p.C_mbl(i)));
    EXPECT_NEAR(p.C_Abl(i), c0 * integral(Yi, 0, L), tol(p.C_Abl(i)));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(p.C_bl(i, k), c0 * integral(mul(Yi, deriv(shapes[k])), 0, L), tol(p.C_bl(i, k)));
      EXPECT_NEAR(p.C_dbl(i, k), c0 * integral(mul(Yi, shapes[k]), 0, L), tol(p.C_dbl(i, k)));
    }
  }
}

TEST(DataProgram, DirectModesAreHermiteInSpaceAndLinearInTime) {
  // bending.model = "direct": mode values and slopes on stations at two node times. With cubic
  // shapes the cubic Hermite interpolation between stations is exact (rounding only), and the
  // Data Program interpolates every modal quantity linearly in time between the nodes.
  VehicleDescription v = readVehicleToml(kVehicle);
  v.bending_moment.model = BendingMomentSpec::Model::Direct;  // "computed" needs the beam's masses
  v.bending_moment.Mp_alpha = v.bending_moment.Mp_beta = TimeTable{Table1D({0.0}, {0.0}), {}};
  for (auto& m : v.bending_moment.Mp_eta) m = TimeTable{Table1D({0.0}, {0.0}), {}};
  const Poly shapes[3] = {{1, -0.03, 0.0004, -0.000002}, {-0.5, 0.02, 0.0001, 0.0000012}, {0.3, 0.01, -0.0005, 0.000004}};
  BendingSpec& b = v.bending;
  b.model = BendingSpec::Model::Direct;
  for (int s = 0; s <= 20; ++s) b.stations.push_back(5.0 * s);
  for (double t : {20.0, 40.0}) {
    ModeSetNode n;
    n.t = t;
    const double k = t / 20.0;  // node 1: factor 1, node 2: factor 2 (on frequencies and masses)
    n.omega_b << 6 * k, 15 * k, 25 * k;
    n.zeta_b << 0.005, 0.005, 0.005;
    n.T << 4e5 * k, 3e5 * k, 2e5 * k;
    for (int i = 0; i < 3; ++i)
      for (double x : b.stations) {
        n.Y[i].push_back(k * eval(shapes[i], x));
        n.Yp[i].push_back(k * eval(deriv(shapes[i]), x));
      }
    b.nodes.push_back(n);
  }
  for (double t : {20.0, 30.0, 40.0}) {
    const PhysicalPoint p = evaluatePhysicalPoint(v, t);
    const double k = t / 20.0;  // linear in time between the nodes: exactly t/20 here
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(p.omega_b(i), b.nodes[0].omega_b(i) * k, 1e-12 * p.omega_b(i));
      EXPECT_NEAR(p.T(i), b.nodes[0].T(i) * k, 1e-12 * p.T(i));
      EXPECT_NEAR(p.Y_E(i), k * eval(shapes[i], p.x_E), 1e-12);
      EXPECT_NEAR(p.Yp_a(i), k * eval(deriv(shapes[i]), p.x_a), 1e-14);
      EXPECT_NEAR(p.Yp_G(i), k * eval(deriv(shapes[i]), p.x_G), 1e-14);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.Y_s(i, j), k * eval(shapes[i], p.x_s(j)), 1e-12);
    }
  }
}
