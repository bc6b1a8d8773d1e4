// ARKODE on the vehicle's two forms (ArkodeOptions::mass_matrix): M(t) y' = F with ARKODE solving
// M, or y' = rhs with the model solving M inside its right-hand side (CVODE's form). The two are
// the same ODE, so both must match a tight CVODE reference on the synthetic closed loop
// (tests/support/closed_loop_vehicle.hpp), and only the first does mass-matrix work.
#include <gtest/gtest.h>

#include <vector>

#include "lvsim/solvers/arkode_integrator.hpp"
#include "lvsim/solvers/cvode_integrator.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "support/closed_loop_vehicle.hpp"

using namespace lvsim;

namespace {

struct Samples : Observer {
  std::vector<Eigen::VectorXd> y;
  void sample(double, const Eigen::VectorXd& s, int, bool is_event) override {
    if (!is_event) y.push_back(s);
  }
};

ClosedLoopVehicle loop() {
  test::Case k;
  k.accel = AccelMethod::LU;
  return test::makeVehicle(k);
}

Eigen::VectorXd initialState(const ClosedLoopVehicle& v) {
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(v.size());
  y0(kPhi) = 1e-3;
  return y0;
}

DriverOptions span() {
  DriverOptions d;
  d.t0 = 0;
  d.t_final = 2;
  d.dt_out = 0.01;
  return d;
}

// Largest |a - b| over the samples, per state as a fraction of the reference's peak of that state.
double worstOfPeak(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& ref) {
  EXPECT_EQ(a.size(), ref.size());
  const Eigen::Index n = ref.front().size();
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(n), diff = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < std::min(a.size(), ref.size()); ++k) {
    peak = peak.cwiseMax(ref[k].cwiseAbs());
    diff = diff.cwiseMax((a[k] - ref[k]).cwiseAbs());
  }
  return (diff.array() / peak.array().max(1e-6 * peak.maxCoeff())).maxCoeff();
}

HybridResult arkode(bool mass_matrix, Samples& s) {
  ClosedLoopVehicle v = loop();
  ArkodeOptions o;
  o.table = "ARKODE_VERNER_8_5_6";
  o.rtol = 1e-11;
  o.atol = 1e-15;
  o.mass_matrix = mass_matrix;
  return runHybridArkode(v, initialState(v), o, span(), &s);
}

// rtol 1e-11 for 2 s of the loop: measured 1.5e-9 (mass matrix) and 1.2e-9 (y' = rhs) of peak at
// the output samples; the bound 1e-8 leaves a factor 7, and a wrong form (a missing M, a stale
// M(t)) is off by O(1). The samples are interpolated (Lagrange: with the Hermite interpolant the
// y' = rhs form erred by 4.2e-8, arkode_integrator.cpp).
TEST(ArkodeForms, BothFormsMatchCvode) {
  ClosedLoopVehicle v = loop();
  CvodeOptions c;
  c.method = CvodeMethod::adams;
  c.rtol = 1e-13;
  c.atol = 1e-17;
  c.jacobian = JacobianKind::analytic;
  c.max_steps = 100000;
  Samples ref, with_mass, without_mass;
  ASSERT_EQ(runHybridCvode(v, initialState(v), c, span(), &ref).status, RunStatus::ok);
  const HybridResult m = arkode(true, with_mass), r = arkode(false, without_mass);
  ASSERT_EQ(m.status, RunStatus::ok) << m.message;
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_LT(worstOfPeak(with_mass.y, ref.y), 1e-8);
  EXPECT_LT(worstOfPeak(without_mass.y, ref.y), 1e-8);
  EXPECT_GT(m.stats.total.at("mass_solves"), 0);
  EXPECT_EQ(r.stats.total.count("mass_solves"), 0u);  // no mass-matrix solver attached
}

}  // namespace
