#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "lvsim/model/beam.hpp"
#include "support/dense_modes.hpp"
#include "support/quadrature.hpp"

using lvsim::BeamModel;
using lvsim::BeamModes;
using lvsim::computeBeamModes;
using lvsim::LumpedMass;

namespace {

// Saturn-like scale: L = 100 m, mu = 2e4 kg/m, EI = 5e11 N m^2 (first mode about 1.8 Hz).
constexpr double kL = 100, kMu = 2e4, kEI = 5e11;

BeamModel uniformBeam() { return BeamModel{{0, kL}, {kMu, kMu}, {kEI, kEI}, {}}; }

// Non-uniform beam with lumped masses: mu and EI taper and step (closely spaced stations), an
// engine-like mass with inertia at the gimbal plane, an interior mass, a payload at the nose.
BeamModel irregularBeam() {
  BeamModel b{{0, 20, 20.5, 60, 100}, {3e4, 2.5e4, 1.2e4, 1.0e4, 0.6e4}, {8e11, 7e11, 4e11, 3e11, 1e11}, {}};
  b.lumped = {{0, 4e4, 2e5}, {37.3, 1.5e4, 0}, {100, 2e4, 5e4}};
  return b;
}

// Bisection for a root of f in [a, b] (f(a), f(b) of opposite sign) to machine precision.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int k = 0; k < 200 && b - a > 1e-15 * b; ++k) {
    const double c = 0.5 * (a + b), fc = f(c);
    if ((fc < 0) == (fa < 0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}

// beta_n L of the uniform free-free beam: roots of cos(s) cosh(s) = 1, near (n + 1/2) pi.
double freeFreeRoot(int n) {
  const double c = (n + 0.5) * M_PI;
  return bisect([](double s) { return std::cos(s) - 1 / std::cosh(s); }, c - 0.3, c + 0.3);
}

// Analytic uniform free-free mode shape (x in [0, L]) and its slope, up to a factor.
double analyticY(double s, double x, int d) {
  const double z = s * x / kL, k = s / kL;
  const double sigma = (std::cosh(s) - std::cos(s)) / (std::sinh(s) - std::sin(s));
  if (d == 0) return std::cosh(z) + std::cos(z) - sigma * (std::sinh(z) + std::sin(z));
  return k * (std::sinh(z) - std::sin(z) - sigma * (std::cosh(z) + std::cos(z)));
}

using lvsim::test::gauss;

// Integral of f * mu over the irregular beam's span, split at stations and mesh nodes so that the
// integrand (piecewise-linear mu times mode cubics) is a polynomial on every piece.
double integrateMu(const BeamModel& b, const BeamModes& bm, const std::function<double(double)>& f) {
  std::vector<double> cuts = bm.nodes;
  cuts.insert(cuts.end(), b.x.begin(), b.x.end());
  std::sort(cuts.begin(), cuts.end());
  double sum = 0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (cuts[k + 1] <= cuts[k]) continue;
    sum += gauss(
        [&](double x) {
          const auto it = std::upper_bound(b.x.begin(), b.x.end(), x);
          const std::size_t j =
              std::min<std::size_t>(static_cast<std::size_t>(it - b.x.begin()), b.x.size() - 1);
          const double t = (x - b.x[j - 1]) / (b.x[j] - b.x[j - 1]);
          return f(x) * ((1 - t) * b.mu[j - 1] + t * b.mu[j]);
        },
        cuts[k], cuts[k + 1], 1);
  }
  return sum;
}

}  // namespace

TEST(Beam, UniformFreeFreeFrequencies) {
  // Reference beta_n L: the bisection roots agree with the textbook 4.7300, 7.8532, 10.9956.
  const double textbook[3] = {4.7300, 7.8532, 10.9956};
  for (int n = 1; n <= 3; ++n) EXPECT_NEAR(freeFreeRoot(n), textbook[n - 1], 5e-5);
  // beta L = (mu omega^2 / EI)^(1/4) L. 10 elements already give 0.1 % on mode 3 (error 4.6e-4);
  // with 100 the O(h^4) error extrapolated from 32 elements (4.8e-6 * (32/100)^4 = 5e-8) is the
  // largest, so 1e-7 is the bound.
  for (int ne : {10, 100}) {
    const BeamModes bm = computeBeamModes(uniformBeam(), 3, ne);
    for (int i = 0; i < 3; ++i) {
      const double betaL = std::pow(kMu * bm.omega_b[i] * bm.omega_b[i] / kEI, 0.25) * kL;
      EXPECT_NEAR(betaL / freeFreeRoot(i + 1) - 1, 0, ne == 10 ? 1e-3 : 1e-7)
          << "mode " << i + 1 << " ne " << ne;
    }
    // The discarded pair is rigid: roundoff level against omega_1^2 = 125 rad^2/s^2.
    EXPECT_LT(std::abs(bm.omega2_rigid[0]), 1e-6);
    EXPECT_LT(std::abs(bm.omega2_rigid[1]), 1e-6);
  }
}

TEST(Beam, FrequencyConvergesAtFourthOrderFromAbove) {
  // Hermite cubics with consistent mass: Rayleigh-Ritz upper bounds, eigenvalue error O(h^4). The
  // observed order approaches 4 as h shrinks; at 8 elements mode 3 (beta h = 1.4) is pre-asymptotic.
  std::array<std::array<double, 3>, 4> err{};
  const int ne[4] = {4, 8, 16, 32};
  for (int k = 0; k < 4; ++k) {
    const BeamModes bm = computeBeamModes(uniformBeam(), 3, ne[k]);
    for (int i = 0; i < 3; ++i) {
      const double s = freeFreeRoot(i + 1), omega = s * s / (kL * kL) * std::sqrt(kEI / kMu);
      err[k][i] = bm.omega_b[i] / omega - 1;
      EXPECT_GT(err[k][i], 0) << "mode " << i + 1 << " ne " << ne[k];
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int k = 1; k < 3; ++k) {
      const double order = std::log2(err[k][i] / err[k + 1][i]);
      EXPECT_NEAR(order, 4.0, 0.3) << "mode " << i + 1 << ", " << ne[k] << " -> " << ne[k + 1] << " elements";
    }
}

TEST(Beam, UniformGeneralizedMassIsQuarterMassAndShapesMatch) {
  // Analytic check of T = mu L / 4: int_0^L Y^2 dx / Y(L)^2 = L / 4 for every free-free mode, by
  // quadrature of the analytic shape (200 Gauss pieces: error far below 1e-12).
  for (int n = 1; n <= 3; ++n) {
    const double s = freeFreeRoot(n), yL = analyticY(s, kL, 0);
    const double ratio =
        gauss([&](double x) { return std::pow(analyticY(s, x, 0) / yL, 2); }, 0, kL, 200) / kL;
    EXPECT_NEAR(ratio, 0.25, 1e-12) << "mode " << n;
  }
  // FE at 100 elements, observed worst case (mode 3) with the order seen over 25, 50, 100, 200
  // elements: T_i 4.1e-7 and Y 3.6e-7 (O(h^4)), slope Y' L 1.1e-4 (O(h^3): the slope of a cubic
  // interpolant). Bounds: 1e-6, 1e-6, 3e-4.
  const BeamModes bm = computeBeamModes(uniformBeam(), 3, 100);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(bm.T[i] / (kMu * kL / 4) - 1, 0, 1e-6) << "mode " << i + 1;
    const double s = freeFreeRoot(i + 1), yL = analyticY(s, kL, 0);
    EXPECT_DOUBLE_EQ(bm.Y(i, kL), 1.0);
    for (double x : {0.0, 13.7, 50.0, 71.1, 100.0}) {
      EXPECT_NEAR(bm.Y(i, x), analyticY(s, x, 0) / yL, 1e-6) << "mode " << i + 1 << " x " << x;
      EXPECT_NEAR(bm.Yp(i, x) * kL, analyticY(s, x, 1) / yL * kL, 3e-4) << "mode " << i + 1 << " x " << x;
    }
  }
}

TEST(Beam, ModesAreMassOrthogonalAndOrthogonalToRigidMotion) {
  const BeamModel b = irregularBeam();
  const BeamModes bm = computeBeamModes(b, 3, 60);
  // Independent quadrature of the mode functions Y, Y' (not the assembled M): the consistent mass
  // matrix is the exact integral, so orthogonality holds to roundoff (1e-10 relative to T).
  const auto lumpedSum = [&](const std::function<double(const LumpedMass&)>& f) {
    double s = 0;
    for (const LumpedMass& p : b.lumped) s += f(p);
    return s;
  };
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double g = integrateMu(b, bm, [&](double x) { return bm.Y(i, x) * bm.Y(j, x); }) +
                       lumpedSum([&](const LumpedMass& p) {
                         return p.m * bm.Y(i, p.x) * bm.Y(j, p.x) + p.I * bm.Yp(i, p.x) * bm.Yp(j, p.x);
                       });
      EXPECT_NEAR(g, i == j ? bm.T[i] : 0.0, 1e-10 * std::sqrt(bm.T[i] * bm.T[j])) << i << "," << j;
    }
    // Rigid translation and rotation about x_cg; scale: the same sums with |Y|.
    const double trans = integrateMu(b, bm, [&](double x) { return bm.Y(i, x); }) +
                         lumpedSum([&](const LumpedMass& p) { return p.m * bm.Y(i, p.x); });
    const double transScale = integrateMu(b, bm, [&](double x) { return std::abs(bm.Y(i, x)); });
    const double rot = integrateMu(b, bm, [&](double x) { return (x - bm.x_cg) * bm.Y(i, x); }) +
                       lumpedSum([&](const LumpedMass& p) {
                         return p.m * (p.x - bm.x_cg) * bm.Y(i, p.x) + p.I * bm.Yp(i, p.x);
                       });
    const double rotScale =
        integrateMu(b, bm, [&](double x) { return std::abs((x - bm.x_cg) * bm.Y(i, x)); });
    EXPECT_NEAR(trans / transScale, 0, 1e-10) << "mode " << i + 1;
    EXPECT_NEAR(rot / rotScale, 0, 1e-10) << "mode " << i + 1;
  }
  // Stiffness orthogonality from the assembled K: phi_i^T K phi_j = omega_i^2 T_i delta_ij.
  const lvsim::BeamMatrices mat = lvsim::assembleBeam(b, 60);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double k = bm.phi.col(i).dot(mat.K * bm.phi.col(j));
      const double scale = bm.omega_b[i] * bm.omega_b[j] * std::sqrt(bm.T[i] * bm.T[j]);
      EXPECT_NEAR(k / scale, i == j ? 1.0 : 0.0, 1e-10) << i << "," << j;
    }
}

TEST(Beam, RigidPropertiesExactAndConsistentWithMassMatrix) {
  // mu = 3 - x on [0, 2] plus 2 kg (I = 0.5) at x = 2, worked by hand:
  // m = 4 + 2 = 6; sum m x = 10/3 + 4 = 22/3, x_cg = 11/9; sum m x^2 = 4 + 8 = 12,
  // I = 12 - 6 (11/9)^2 + 0.5 = 12.5 - 242/27.
  BeamModel b{{0, 2}, {3, 1}, {1, 1}, {{2, 2, 0.5}}};
  const lvsim::RigidProperties r = lvsim::rigidProperties(b);
  EXPECT_NEAR(r.m, 6, 1e-14);
  EXPECT_NEAR(r.x_cg, 11.0 / 9, 1e-14);
  EXPECT_NEAR(r.I, 12.5 - 242.0 / 27, 1e-14);
  // Rigid motions lie in the Hermite space, so the consistent mass matrix reproduces m and I exactly.
  const BeamModel ib = irregularBeam();
  const lvsim::RigidProperties ri = lvsim::rigidProperties(ib);
  const lvsim::BeamMatrices mat = lvsim::assembleBeam(ib, 37);
  Eigen::VectorXd t = Eigen::VectorXd::Zero(mat.M.rows()), rot = t;
  for (std::size_t k = 0; k < mat.nodes.size(); ++k) {
    t(2 * k) = 1;
    rot(2 * k) = mat.nodes[k] - ri.x_cg;
    rot(2 * k + 1) = 1;
  }
  EXPECT_NEAR(t.dot(mat.M * t) / ri.m, 1, 1e-13);
  EXPECT_NEAR(rot.dot(mat.M * rot) / ri.I, 1, 1e-12);
  EXPECT_NEAR(t.dot(mat.M * rot) / (ri.m * kL), 0, 1e-13);
  EXPECT_NEAR((mat.K * t).norm() / mat.K.norm(), 0, 1e-14);
}

namespace {
// Exact frequencies of a uniform free-free beam with one lumped mass (m, I) at x_p, by transfer
// matrices of the state (w, w', EI w'', EI w''') with Krylov functions; across the mass
// [EI w'''] = omega^2 m w and [EI w''] = -omega^2 I w' (from the kinetic energy (m w^2 + I w'^2) / 2).
Eigen::Matrix4d field(double beta, double len) {
  const double z = beta * len, S = (std::cosh(z) + std::cos(z)) / 2, T = (std::sinh(z) + std::sin(z)) / 2,
               U = (std::cosh(z) - std::cos(z)) / 2, V = (std::sinh(z) - std::sin(z)) / 2, b = beta, e = kEI;
  Eigen::Matrix4d F;
  // clang-format off
  F << S,             T / b,         U / (e * b * b), V / (e * b * b * b),
       b * V,         S,             T / (e * b),     U / (e * b * b),
       e * b * b * U, e * b * V,     S,               T / b,
       e * b * b * b * T, e * b * b * U, b * V,       S;
  // clang-format on
  return F;
}
double endDeterminant(double s, const LumpedMass& p) {
  const double beta = s / kL, omega2 = kEI * std::pow(beta, 4) / kMu;
  Eigen::Matrix4d J = Eigen::Matrix4d::Identity();
  J(3, 0) = omega2 * p.m;
  J(2, 1) = -omega2 * p.I;
  const Eigen::Matrix4d G = field(beta, kL - p.x) * J * field(beta, p.x);
  // Free ends: moment and shear vanish at both ends; unknowns w(0), w'(0).
  return (G(2, 0) * G(3, 1) - G(2, 1) * G(3, 0)) / std::pow(std::cosh(s), 2);
}
std::array<double, 3> exactLumpedFrequencies(const LumpedMass& p) {
  std::array<double, 3> omega{};
  int found = 0;
  const auto f = [&](double s) { return endDeterminant(s, p); };
  for (double s = 0.5; found < 3 && s < 20; s += 0.01)
    if ((f(s) < 0) != (f(s + 0.01) < 0)) {
      const double r = bisect(f, s, s + 0.01) / kL;
      omega[found++] = r * r * std::sqrt(kEI / kMu);
    }
  return omega;
}
}  // namespace

TEST(Beam, LumpedMassesMatchTransferMatrixSolution) {
  // Mass half the beam's, with rotary inertia, at the nose and at an interior station. Both are
  // mesh nodes, so the O(h^4) rate holds: observed errors at 100 elements 2.5e-10 .. 2.7e-8 (mode 3),
  // in line with the bare beam's 5e-8; bound 1e-7. (Off-node, the inertia's moment jump would cut the
  // rate to O(h); that is why assembleBeam puts nodes at lumped-mass stations.)
  const LumpedMass tip{kL, 0.5 * kMu * kL, 0.02 * kMu * kL * kL * kL};
  const LumpedMass mid{37.3, 0.5 * kMu * kL, 0.01 * kMu * kL * kL * kL};
  for (const LumpedMass& p : {tip, mid}) {
    BeamModel b = uniformBeam();
    b.lumped = {p};
    const BeamModes bm = computeBeamModes(b, 3, 100);
    EXPECT_NE(std::find(bm.nodes.begin(), bm.nodes.end(), p.x), bm.nodes.end());
    const std::array<double, 3> exact = exactLumpedFrequencies(p);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(bm.omega_b[i] / exact[i] - 1, 0, 1e-7) << "mass at " << p.x << ", mode " << i + 1;
  }
  // Without the mass the transfer-matrix determinant reproduces cos cosh = 1.
  const std::array<double, 3> bare = exactLumpedFrequencies(LumpedMass{50, 0, 0});
  EXPECT_NEAR(std::sqrt(bare[0] / std::sqrt(kEI / kMu)) * kL, freeFreeRoot(1), 1e-12);
}

TEST(Beam, RejectsBadInput) {
  const auto throwsWith = [](const BeamModel& b, int nModes, int ne, const std::string& what) {
    try {
      computeBeamModes(b, nModes, ne);
      ADD_FAILURE() << "no throw, expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  BeamModel b = uniformBeam();
  throwsWith(BeamModel{{0}, {1}, {1}, {}}, 3, 10, "at least 2 stations");
  throwsWith(BeamModel{{0, 1}, {1}, {1, 1}, {}}, 3, 10, "differ in length");
  throwsWith(BeamModel{{0, 1, 1}, {1, 1, 1}, {1, 1, 1}, {}}, 3, 10, "strictly increasing");
  throwsWith(BeamModel{{0, 1}, {1, 0}, {1, 1}, {}}, 3, 10, "mu must be finite and > 0");
  throwsWith(BeamModel{{0, 1}, {1, 1}, {-1, 1}, {}}, 3, 10, "EI must be finite and > 0");
  throwsWith(BeamModel{{0, 1}, {1, 1}, {1, 1}, {{1.5, 1, 0}}}, 3, 10, "outside the span");
  throwsWith(BeamModel{{0, 1}, {1, 1}, {1, 1}, {{0.5, 0, 0}}}, 3, 10, "has mass 0");
  throwsWith(BeamModel{{0, 1}, {1, 1}, {1, 1}, {{0.5, 1, -1}}}, 3, 10, "pitch inertia");
  throwsWith(b, 3, 1, "too small");
  throwsWith(b, 0, 10, "nModes must be >= 1");
  throwsWith(b, 5, 2, "too small");  // 6 DOFs hold 2 rigid + at most 4 elastic modes
  const BeamModes bm = computeBeamModes(b, 4, 2);
  EXPECT_EQ(bm.nModes(), 4);
  EXPECT_THROW(bm.Y(0, kL + 1e-9), std::invalid_argument);
  EXPECT_THROW(bm.Yp(4, 1.0), std::invalid_argument);
}

TEST(Beam, MeshHasNodesAtLumpedMassesAndIsUniformOtherwise) {
  const BeamModel b = irregularBeam();  // lumped masses at 0, 37.3, 100
  const lvsim::BeamMatrices mat = lvsim::assembleBeam(b, 60);
  ASSERT_EQ(mat.nodes.size(), 61u);
  EXPECT_NE(std::find(mat.nodes.begin(), mat.nodes.end(), 37.3), mat.nodes.end());
  // 60 elements over two segments (37.3 m, 62.7 m): 23 + 37 minimises the longest element
  // (62.7/37 = 1.6946 m; 22 + 38 would give 37.3/22 = 1.6955 m).
  double hmin = 1e9, hmax = 0;
  for (std::size_t k = 0; k + 1 < mat.nodes.size(); ++k) {
    hmin = std::min(hmin, mat.nodes[k + 1] - mat.nodes[k]);
    hmax = std::max(hmax, mat.nodes[k + 1] - mat.nodes[k]);
  }
  EXPECT_NEAR(hmax, 62.7 / 37, 1e-12);
  EXPECT_NEAR(hmin, 37.3 / 23, 1e-12);
  const lvsim::BeamMatrices uni = lvsim::assembleBeam(uniformBeam(), 8);
  for (std::size_t k = 0; k < uni.nodes.size(); ++k) EXPECT_NEAR(uni.nodes[k], 12.5 * k, 1e-12);
  EXPECT_THROW(lvsim::assembleBeam(b, 1), std::invalid_argument);  // 2 segments need 2 elements
}

TEST(Beam, DrainingColumnGivesSmoothFrequencies) {
  // The Data Program moves a liquid surface through a fixed mesh. With mu integrated exactly between
  // stations, omega_1(s) is smooth in the surface station s even as s crosses the node at 50 m (k = 5):
  // the second differences (observed 2.08e-4 .. 2.17e-4 rad/s) drift slowly, with no spike or step,
  // so each stays within 10 % of their mean. Sampling mu without splitting at stations would not.
  const int n = 11;
  std::vector<double> w;
  for (int k = 0; k < n; ++k) {
    const double s = 48.75 + 0.25 * k;
    const BeamModel b{{0, s, s + 0.01, kL}, {3 * kMu, 3 * kMu, kMu, kMu}, {kEI, kEI, kEI, kEI}, {}};
    w.push_back(computeBeamModes(b, 1, 40).omega_b[0]);
  }
  std::vector<double> d2;
  for (int k = 1; k + 1 < n; ++k) d2.push_back(w[k + 1] - 2 * w[k] + w[k - 1]);
  const double mean = std::accumulate(d2.begin(), d2.end(), 0.0) / static_cast<double>(d2.size());
  for (std::size_t k = 0; k < d2.size(); ++k) EXPECT_NEAR(d2[k] / mean, 1, 0.1) << "k " << k + 1;
}

// The shift-invert Lanczos modes equal a dense long-double decomposition of the same matrices
// (tests/support/dense_modes.hpp; the vehicles' beam models: tests/io/test_beam_modes.cpp).
TEST(Beam, LanczosModesEqualDenseLongDoubleModes) {
  lvsim::test::expectModesMatchDenseLongDouble(irregularBeam(), 60, "irregular beam, 60 elements");
  lvsim::test::expectModesMatchDenseLongDouble(irregularBeam(), 120, "irregular beam, 120 elements");
  lvsim::test::expectModesMatchDenseLongDouble(uniformBeam(), 2, "uniform beam, 2 elements");
}
