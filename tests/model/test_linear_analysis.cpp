// Frequency response and stability margins (model/linear_analysis.*) on the rigid attitude loop in
// closed form: phi'' = mu_a phi - mu_c beta, beta_c = a0 phi + a1 phi' (ideal actuator), the loop
// broken at beta: L(s) = mu_c (a0 + a1 s) / (s^2 - mu_a), characteristic s^2 + mu_c a1 s + mu_c a0 - mu_a.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/model/linear_analysis.hpp"

namespace lvsim {
namespace {

constexpr double mu_a = 0.3, mu_c = 2.0, a0 = 0.9, a1 = 0.69;  // 1/s^2, 1/s^2, rad/rad, s

// Open loop from the injected beta to the computed beta_c; L = -beta_c/beta (negative feedback).
StateSpace rigidLoop() {
  StateSpace s;
  s.A = (Eigen::MatrixXd(2, 2) << 0, 1, mu_a, 0).finished();
  s.B = Eigen::Vector2d(0, -mu_c);
  s.C = -Eigen::RowVector2d(a0, a1);
  s.D = 0;
  return s;
}

TEST(LinearAnalysis, ClosedLoopPolesAreTheRootsOfTheCharacteristicPolynomial) {
  const StateSpace s = rigidLoop();
  const Eigen::MatrixXd A_cl = s.A - s.B * s.C;  // beta = beta_c = -C x
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A_cl).eigenvalues();
  const double b = mu_c * a1, c = mu_c * a0 - mu_a;  // s^2 + b s + c, complex roots here
  ASSERT_LT(b * b, 4 * c);
  const std::complex<double> r(-b / 2, std::sqrt(4 * c - b * b) / 2);
  for (const auto& l : lambda) EXPECT_LE(std::min(std::abs(l - r), std::abs(l - std::conj(r))), 1e-10 * std::abs(r));
}

TEST(LinearAnalysis, LoopResponseIsTheTransferFunction) {
  const StateSpace s = rigidLoop();
  for (double w : {0.01, 0.3, 1.0, 3.0, 30.0}) {
    const std::complex<double> jw(0, w);
    const std::complex<double> exact = mu_c * (a0 + a1 * jw) / (jw * jw - mu_a);
    EXPECT_LE(std::abs(loopResponse(s, w) - exact), 1e-14 * std::abs(exact)) << w;
  }
}

TEST(LinearAnalysis, MarginsEqualTheAnalyticValues) {
  const StateSpace s = rigidLoop();
  std::vector<double> grid = frequencyGrid(1e-3, 1e3, 20, {});
  grid.insert(grid.begin(), 0.0);  // the static (aerodynamic) phase crossover at w = 0
  const std::vector<Crossing> c = stabilityMargins(s, grid);
  ASSERT_EQ(c.size(), 2u);
  // w = 0: L(0) = -mu_c a0 / mu_a, real negative: the low-frequency aerodynamic gain margin.
  EXPECT_EQ(c[0].kind, CrossingKind::Phase);
  EXPECT_EQ(c[0].w, 0.0);
  EXPECT_NEAR(c[0].margin, 20 * std::log10(mu_a / (mu_c * a0)), 1e-8);
  // |L| = 1: w^4 + (2 mu_a - mu_c^2 a1^2) w^2 + mu_a^2 - mu_c^2 a0^2 = 0; PM = atan(a1 w / a0).
  const double p = 2 * mu_a - mu_c * mu_c * a1 * a1, q = mu_a * mu_a - mu_c * mu_c * a0 * a0;
  const double wc = std::sqrt((-p + std::sqrt(p * p - 4 * q)) / 2);
  EXPECT_EQ(c[1].kind, CrossingKind::Gain);
  EXPECT_NEAR(c[1].w, wc, 1e-8 * wc);
  EXPECT_NEAR(c[1].margin, std::atan(a1 * wc / a0) * 180 / M_PI, 1e-8);
}

TEST(LinearAnalysis, GridIsDenseNearModesAndAnEmptyGridIsAnError) {
  const std::vector<double> g = frequencyGrid(0.1, 100, 10, {6.8});
  EXPECT_TRUE(std::is_sorted(g.begin(), g.end()));
  EXPECT_GE(std::count_if(g.begin(), g.end(), [](double w) { return std::abs(w / 6.8 - 1) <= 0.05 + 1e-12; }), 41);
  EXPECT_THROW(frequencyGrid(10, 1, 10, {}), std::invalid_argument);
  EXPECT_THROW(frequencyGrid(0, 1, 10, {}), std::invalid_argument);
  EXPECT_THROW(stabilityMargins(rigidLoop(), {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace lvsim
