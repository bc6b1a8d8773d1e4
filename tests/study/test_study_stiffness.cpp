// The stiffness study's numerics (study/study_stiffness.hpp): mode tracking by eigenvector share
// through a frequency crossing (where sorting by |lambda| swaps the modes), its invariance to the
// states' units, conjugate halves kept apart, and the rounding gap of the stiffness ratio's rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/study/study_stiffness.hpp"

using namespace lvsim;

namespace {

// Two damped oscillators on separate state pairs, frequencies w1 = 1 + t (states 0, 1) and
// w2 = 3 - t (states 2, 3), crossing at t = 1; a coupling k from oscillator 2 into 1 (one way: A
// stays block triangular, so the eigenvalues are exactly the oscillators' while the right
// eigenvectors of oscillator 2 reach into states 0, 1); the states scaled by `scale`
// (A -> D A D^-1: other units, the same eigenvalues).
Eigen::MatrixXd oscillators(double t, double k, const Eigen::Vector4d& scale) {
  const double w1 = 1 + t, w2 = 3 - t, z = 0.005;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 1) = 1, A(1, 0) = -w1 * w1, A(1, 1) = -2 * z * w1;
  A(2, 3) = 1, A(3, 2) = -w2 * w2, A(3, 3) = -2 * z * w2;
  A(1, 2) = k;
  const Eigen::Matrix4d D = scale.asDiagonal();
  return D * A * D.inverse();
}

std::vector<EigenDecomposition> sweep(double k, const Eigen::Vector4d& scale, std::vector<double>& times) {
  std::vector<EigenDecomposition> d;
  times.clear();
  for (int i = 0; i < 20; ++i) times.push_back(0.05 + 0.1 * i);  // never exactly at the crossing
  for (double t : times) d.push_back(eigenDecompose(oscillators(t, k, scale)));
  return d;
}

// Slot order at the first time: by |lambda|, then decreasing Im (the sort of identifyModes).
std::vector<int> byMagnitude(const EigenDecomposition& d) {
  std::vector<int> o(static_cast<std::size_t>(d.lambda.size()));
  std::iota(o.begin(), o.end(), 0);
  std::sort(o.begin(), o.end(), [&](int a, int b) {
    if (std::abs(d.lambda(a)) != std::abs(d.lambda(b))) return std::abs(d.lambda(a)) < std::abs(d.lambda(b));
    return d.lambda(a).imag() > d.lambda(b).imag();
  });
  return o;
}

}  // namespace

TEST(StiffnessTracking, FollowsEachOscillatorThroughTheFrequencyCrossing) {
  for (const Eigen::Vector4d& scale : {Eigen::Vector4d(1, 1, 1, 1), Eigen::Vector4d(1e3, 1, 1e-2, 10)}) {
    std::vector<double> t;
    const std::vector<EigenDecomposition> d = sweep(0.5, scale, t);
    const ModeTracks tr = trackModes(d, byMagnitude(d.front()));
    // At t = 0.05 slots 0, 1 are oscillator 1 (w = 1.05, the slower), slots 2, 3 oscillator 2.
    for (std::size_t k = 0; k < t.size(); ++k)
      for (int j = 0; j < 4; ++j) {
        const std::complex<double> l = d[k].lambda(tr.index[k][static_cast<std::size_t>(j)]);
        const double w = j < 2 ? 1 + t[k] : 3 - t[k];
        // |lambda| = w exactly for lambda = w (-zeta +- i sqrt(1 - zeta^2)); the eigensolver's
        // backward error is a few ulps of |A| (<= 1e5 with the scaling): 1e-9 relative.
        EXPECT_NEAR(std::abs(l), w, 1e-9 * w) << "t = " << t[k] << " slot " << j;
        EXPECT_EQ(l.imag() > 0, j % 2 == 0) << "conjugate halves swapped at t = " << t[k];
        EXPECT_GT(tr.share[k][static_cast<std::size_t>(j)], 0.9);
      }
    // Sorting by magnitude would have swapped the oscillators after the crossing.
    EXPECT_NE(byMagnitude(d.back())[0], tr.index.back()[0]);
  }
}

TEST(StiffnessTracking, IdenticalDecompositionsMatchThemselvesWithShareOne) {
  const EigenDecomposition d = eigenDecompose(oscillators(0.3, 0.0, Eigen::Vector4d(1, 2, 3, 4)));
  std::vector<double> share;
  const std::vector<int> m = matchModes(d, d, share);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(m[static_cast<std::size_t>(i)], i);
    EXPECT_NEAR(share[static_cast<std::size_t>(i)], 1.0, 1e-12);
  }
}

TEST(StiffnessRatio, RoundingRuleAndItsGap) {
  Eigen::VectorXcd l(5);
  // lambda_max = 100; a rounding-level pair at +-1e-7 (1e-9 of max), a growing mode, two decaying.
  l << std::complex<double>(-100, 0), std::complex<double>(1e-7, 0), std::complex<double>(-1e-7, 0),
      std::complex<double>(0.5, 3), std::complex<double>(-0.25, 0);
  EXPECT_EQ(stiffnessRatio(l), 400.0);  // 100 / 0.25, both exact in binary
  const RoundingGap g = roundingGap(l);
  EXPECT_DOUBLE_EQ(g.max_dropped, 1e-9);
  EXPECT_DOUBLE_EQ(g.min_kept, 0.25 / 100);
  // An eigenvalue just beyond the rule's threshold is kept.
  l(2) = std::complex<double>(-2e-6 * 100, 0);
  EXPECT_DOUBLE_EQ(stiffnessRatio(l), 100 / 2e-4);
}
