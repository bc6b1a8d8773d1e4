#pragma once
// The reference for the shift-invert Lanczos beam modes (model/beam.cpp): the same assembled
// matrices decomposed whole by a dense generalized eigensolver in long double (eps 1.1e-19). The
// lowest eigenvalue's condition is about lambda_max / lambda_1 (~1e6 for 120 elements), so this
// reference is good to ~1e-13 there, a double dense solver (the previous implementation) only to
// 1e-11..1e-10 (measured, docs/performance.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lvsim/model/beam.hpp"

namespace lvsim::test {

struct DenseModes {
  std::vector<long double> lambda;                                 // elastic eigenvalues, ascending
  std::vector<Eigen::Matrix<long double, Eigen::Dynamic, 1>> phi;  // unit nose deflection
};

inline DenseModes denseLongDoubleModes(const BeamMatrices& mat, int nModes, long double shift) {
  using ML = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const ML K = Eigen::MatrixXd(mat.K).cast<long double>(), M = Eigen::MatrixXd(mat.M).cast<long double>();
  // M v = nu (K + shift M) v: nu = 1 / (lambda + shift), the largest nu are the lowest modes.
  const Eigen::GeneralizedSelfAdjointEigenSolver<ML> es(M, ML(K + shift * M));
  const Eigen::Index n = K.rows();
  DenseModes d;
  for (int i = 0; i < nModes; ++i) {  // after the 2 rigid-body modes
    d.lambda.push_back(1.0L / es.eigenvalues()(n - 3 - i) - shift);
    d.phi.push_back(es.eigenvectors().col(n - 3 - i) / es.eigenvectors()(n - 2, n - 3 - i));
  }
  return d;
}

// computeBeamModes' 3 elastic modes against the reference: eigenvalues and nose-normalised mode
// vectors (no sign ambiguity) to 1e-12 relative.
inline void expectModesMatchDenseLongDouble(const BeamModel& b, int nElements, const std::string& what) {
  const BeamModes bm = computeBeamModes(b, 3, nElements);
  const long double shift = static_cast<long double>(bm.omega_b[0]) * bm.omega_b[0];
  const DenseModes ref = denseLongDoubleModes(assembleBeam(b, nElements), 3, shift);
  for (int i = 0; i < 3; ++i) {
    const long double lam = static_cast<long double>(bm.omega_b[i]) * bm.omega_b[i];
    EXPECT_LT(std::abs(lam / ref.lambda[i] - 1), 1e-12) << what << " mode " << i + 1;
    const long double scale = ref.phi[i].cwiseAbs().maxCoeff();
    EXPECT_LT((bm.phi.col(i).cast<long double>() - ref.phi[i]).cwiseAbs().maxCoeff() / scale, 1e-12)
        << what << " mode " << i + 1;
  }
}

}  // namespace lvsim::test
