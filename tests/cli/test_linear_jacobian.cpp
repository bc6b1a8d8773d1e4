// The closed loop's analytic Jacobian (ClosedLoopVehicle::jacobian, the linearization of
// `lvsim linearize` and the trim's Newton matrix) against central differences on the small
// vehicle's Data Program output, in every gimbal mode.
#include <gtest/gtest.h>

#include "lvsim/io/run_setup.hpp"

namespace lvsim {
namespace {

// Central differences with a step per state scaled to the state's size; the model is affine in y
// with linear aero, so the difference quotient is exact up to rounding: (eps |f| / h) relative.
Eigen::MatrixXd centralDifferences(ClosedLoopVehicle& m, double t, const Eigen::VectorXd& y) {
  const int n = m.size();
  Eigen::MatrixXd J(n, n);
  Eigen::VectorXd yp = y, ym = y, fp(n), fm(n);
  for (int k = 0; k < n; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(y(k)));
    yp(k) = y(k) + h, ym(k) = y(k) - h;
    m.rhs(t, yp.data(), fp.data());
    m.rhs(t, ym.data(), fm.data());
    J.col(k) = (fp - fm) / (2 * h);
    yp(k) = ym(k) = y(k);
  }
  return J;
}

TEST(LinearJacobian, AnalyticEqualsCentralDifferencesOnTheSmallVehicle) {
  RunSetup s = buildRun(readRunCase(LVSIM_SOURCE_DIR "/tests/data/case_small.toml"));
  ClosedLoopVehicle& m = *s.model;
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(m.size(), 1e-3, 2e-3);
  for (double t : {0.0, 3.0, 7.5}) {
    for (int mode : {0, 1, -1}) {
      m.setMode(mode);
      Eigen::MatrixXd J;
      m.jacobian(t, y.data(), J);
      const Eigen::MatrixXd D = centralDifferences(m, t, y);
      // Entrywise against the column's scale: every column of J feeds rows of very different size.
      for (int k = 0; k < m.size(); ++k) {
        const double scale = std::max(J.col(k).cwiseAbs().maxCoeff(), 1e-300);
        EXPECT_LE((J.col(k) - D.col(k)).cwiseAbs().maxCoeff() / scale, 1e-6)
            << "t = " << t << ", mode " << mode << ", column " << m.stateNames()[k];
      }
    }
  }
}

}  // namespace
}  // namespace lvsim
