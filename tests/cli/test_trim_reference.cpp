// The trim along the reference flight (configs/saturn_v_as506_case.toml; one Data Program for the
// whole program): with linear aero KINSOL equals the direct linear solve at every node; with the
// nonlinear aero option (a crossflow C_N(alpha) and a moving x_cp built on the vehicle's own
// C_Nalpha and x_cp) KINSOL converges at every node.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/io/run_setup.hpp"
#include "lvsim/sim/trim.hpp"

namespace lvsim {
namespace {

class ReferenceTrim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setup_ = new RunSetup(buildRun(readRunCase(LVSIM_SOURCE_DIR "/configs/saturn_v_as506_case.toml"))); }
  static void TearDownTestSuite() { delete setup_; }
  static std::vector<double> nodes() {
    std::vector<double> t;
    for (const Section2& c : setup_->data.coefficients) t.push_back(c.t);
    return t;
  }
  static RunSetup* setup_;
  static void linearEqualsDirectSolve();
  static void nonlinearAeroConverges();
};
RunSetup* ReferenceTrim::setup_ = nullptr;

constexpr double kZero = 1e-6;  // SI floor for the components that are exactly zero at the trim (test_trim.cpp)

double relDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a - b).cwiseAbs().array() / b.cwiseAbs().cwiseMax(kZero).array()).maxCoeff();
}

// ctest runs each test in its own process: one test, one Data Program of the reference vehicle.
TEST_F(ReferenceTrim, LinearTrimEqualsTheDirectSolveAndNonlinearAeroConvergesAtEveryNode) {
  linearEqualsDirectSolve();
  nonlinearAeroConverges();
}

void ReferenceTrim::linearEqualsDirectSolve() {
  ClosedLoopVehicle& m = *setup_->model;
  for (double t : nodes()) {
    const TrimResult r = trimAt(m, t, TrimSpec{});
    ASSERT_TRUE(r.kinsol.converged) << t;
    ASSERT_EQ(r.mode, 0) << "the reference wind trims inside the stop, t = " << t;
    const Eigen::VectorXd yl = linearTrimState(m, t, TrimSpec{});
    EXPECT_LE(relDiff(r.y, yl), 1e-12) << "t = " << t;
  }
}

// C_N = C_Nalpha sin(a) cos(a) + 0.5 sin^2(a) (crossflow), x_cp moving 4 m aft by 20 deg, odd/even.
AeroTable2D crossflowTable(const DataProgramResult& d) {
  std::vector<double> t, alpha;
  for (int j = 0; j <= 90; ++j) alpha.push_back(j * M_PI / 180);
  Eigen::MatrixXd cn(d.points.size(), alpha.size()), xcp(d.points.size(), alpha.size());
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    const PhysicalPoint& p = d.points[i];
    t.push_back(p.t);
    for (std::size_t j = 0; j < alpha.size(); ++j) {
      const double s = std::sin(alpha[j]), c = std::cos(alpha[j]);
      cn(i, j) = p.C_Nalpha * s * c + 0.5 * s * s;
      xcp(i, j) = p.x_cp - 4.0 * std::min(alpha[j] / (20 * M_PI / 180), 1.0);
    }
  }
  return AeroTable2D(t, alpha, cn, xcp);
}

void ReferenceTrim::nonlinearAeroConverges() {
  const RunCase& c = setup_->run_case;
  ClosedLoopVehicle& lin = *setup_->model;
  const std::vector<double> t = nodes();
  std::vector<double> aw;  // the case's alpha_w at the nodes (a knot each)
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(lin.size());
  for (double tk : t) aw.push_back(lin.outputs(tk, zero.data()).alpha_w);
  AeroConfig aero = c.aero;
  aero.nonlinear = true;
  aero.table = crossflowTable(setup_->data);
  ClosedLoopVehicle m(CoefficientTable(t, setup_->data.coefficients, c.interp), c.control, c.stop, aero, Table1D(t, aw));
  int table_nodes = 0, nonlinear_iterations = 0;
  for (double tk : t) {
    const TrimResult r = trimAt(m, tk, TrimSpec{});
    ASSERT_TRUE(r.kinsol.converged) << tk;
    EXPECT_LE(r.kinsol.fnorm, 1e-10) << tk;
    const bool table = r.mode >= 2;  // the regime is consistent with alpha (the hysteresis band allows either)
    EXPECT_TRUE(table ? std::abs(r.outputs.alpha) >= aero.alpha_down : std::abs(r.outputs.alpha) <= aero.alpha_up)
        << "t = " << tk << ", alpha = " << r.outputs.alpha << ", mode " << r.mode;
    table_nodes += table;
    if (table) nonlinear_iterations = std::max(nonlinear_iterations, static_cast<int>(r.kinsol.iterations));
    // Each equation's residual against the largest term balancing in it, |J_ij| max(|y_j|, kZero)
    // (independent of the wrapper's scaling; the floor for the states that are zero at the trim):
    // in equilibrium to 1e-10.
    Eigen::VectorXd d(m.size());
    Eigen::MatrixXd J;
    m.rhs(tk, r.y.data(), d.data());
    m.jacobian(tk, r.y.data(), J);
    const Eigen::MatrixXd terms = J.cwiseAbs() * r.y.cwiseAbs().cwiseMax(kZero).asDiagonal();
    for (int i = 0; i < m.size(); ++i) {
      if (i == kY || i == kDof + kY) continue;  // the drift trim leaves Y' and Y'' free
      EXPECT_LE(std::abs(d(i)), 1e-10 * std::max(terms.row(i).maxCoeff(), 1e-300))
          << "t = " << tk << ", d(" << m.stateNames()[i] << ")/dt";
    }
  }
  std::printf("nonlinear aero: table regime at %d of %zu nodes, up to %d Newton iterations there\n", table_nodes,
              t.size(), nonlinear_iterations);
  EXPECT_GT(table_nodes, static_cast<int>(t.size()) / 2);  // most of the windy flight is above 2 deg
  EXPECT_GE(nonlinear_iterations, 3);                      // Newton on a curved C_N, not one linear step
}

}  // namespace
}  // namespace lvsim
