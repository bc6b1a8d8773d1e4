// The mass-matrix form: D*M is the symmetric positive-definite kinetic-energy matrix (resolved).
#include <gtest/gtest.h>

#include "lvsim/model/mass_matrix.hpp"
#include "support/random_point.hpp"

using namespace lvsim;

namespace {
constexpr double kBetaMax = 5.15 * M_PI / 180.0;
}

TEST(MassMatrix, ScaledMatrixIsSymmetricPositiveDefiniteInResolvedVariant) {
  std::mt19937_64 rng(11);
  for (int n = 0; n < 200; ++n) {
    const Section2 c = computeSection2(test::randomPhysicalPoint(rng), Variant::Resolved);
    for (GimbalMode mode : {GimbalMode::Free, GimbalMode::StuckPos}) {
      const MassSystem s = assembleMassSystem(c, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, mode, kBetaMax);
      Mat9 S = scaledMassMatrix(c, s.M);
      if (mode != GimbalMode::Free) S(kBeta, kBeta) = 1;  // the locked row is e_beta
      // Entries are products of the same inputs in a different order: rounding only.
      EXPECT_LE((S - S.transpose()).cwiseAbs().maxCoeff(), 1e-14 * S.cwiseAbs().maxCoeff());
      EXPECT_EQ(Eigen::LLT<Mat9>(S).info(), Eigen::Success);
      EXPECT_GT(s.M.determinant(), 0);
    }
  }
}

TEST(MassMatrix, LiteralVariantBreaksOnlyBetaPhiAndEtaPhiSymmetry) {
  std::mt19937_64 rng(12);
  const Section2 c = computeSection2(test::randomPhysicalPoint(rng), Variant::Literal1967);
  const MassSystem s = assembleMassSystem(c, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, GimbalMode::Free, kBetaMax);
  const Mat9 S = scaledMassMatrix(c, s.M);
  const Mat9 asym = (S - S.transpose()).cwiseAbs();
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j < kDof; ++j) {
      const bool isEta = (i >= kEta && i < kYs) || (j >= kEta && j < kYs);
      const bool expected = (i == kPhi || j == kPhi) && (i == kBeta || j == kBeta || isEta);
      if (!expected) {
        EXPECT_LE(asym(i, j), 1e-14 * S.cwiseAbs().maxCoeff()) << i << "," << j;
      }
    }
  EXPECT_GT(asym(kBeta, kPhi), 1e-6 * std::sqrt(S(kBeta, kBeta) * S(kPhi, kPhi)));
}

TEST(MassMatrix, FlywheelLimitEngineKeepsInertialAttitude) {
  // E3: with l_E = 0 and no actuator or thrust, beta'' = -phi'' (resolved J_E = +1).
  PhysicalPoint p;
  p.m = 1e6, p.I = 1e8, p.x_cg = 30, p.m_E = 8000, p.l_E = 0, p.I_E = 4e4, p.n_E = 4;
  p.m_s.setConstant(0), p.T.setConstant(1e5);
  const Section2 c = computeSection2(p, Variant::Resolved);
  EXPECT_DOUBLE_EQ(c.J_E, 1.0);
  EXPECT_DOUBLE_EQ(computeSection2(p, Variant::Literal1967).J_E, -1.0);
}

TEST(MassMatrix, MomentumImpactZeroesBetaRateAndKeepsOtherMomenta) {
  std::mt19937_64 rng(13);
  const Section2 c = computeSection2(test::randomPhysicalPoint(rng), Variant::Resolved);
  const MassSystem s = assembleMassSystem(c, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, GimbalMode::Free, kBetaMax);
  const Vec9 qd = test::randomVec9(rng, 0.1);
  const Vec9 qd2 = momentumImpact(s.M, qd);
  EXPECT_NEAR(qd2(kBeta), 0.0, 1e-16);
  const Mat9 MM = scaledMassMatrix(c, s.M);
  const Vec9 p1 = MM * qd, p2 = MM * qd2;
  for (int k = 1; k < kDof; ++k) EXPECT_NEAR(p1(k), p2(k), 1e-12 * MM.row(k).cwiseAbs().dot(qd.cwiseAbs()));
}
