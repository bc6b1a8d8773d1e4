// The RKG path on the closed-loop vehicle (issue 5): the cascade-driven vehicle converges at fourth
// order to a tight CVODE reference on a time-varying case whose stop is never reached.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/io/run_case.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/rkg.hpp"
#include "support/closed_loop_vehicle.hpp"

using namespace lvsim;

namespace {

// The synthetic test vehicle (tests/data/vehicle_small.toml) flying t = 40..42 s through its
// q = 35 kPa peak: time-varying coefficient tables, a calm atmosphere and an initial attitude error.
RunCase smallCase(SolverKind solver, RkgCoefficients coefficients) {
  RunCase c;
  c.file = "(built in test_run_rkg.cpp)";
  c.vehicle = std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml";
  c.t0 = 40, c.t_final = 42;
  c.control.filters = test::syntheticFilters();
  c.control.gains = GainSchedule(test::constantGains(0.9, 0.69, 0.0, 0.0, 0.0));
  c.solver = solver;
  c.rkg_coefficients = coefficients;
  c.initial.values = {{"phi", 0.01}, {"eta_1", 1e-3}};
  return c;
}

// Adams (orders up to 12) at rtol 1e-13: against RKG's own Richardson extrapolant at 62.5 us it errs
// by <= 1.4e-10 of the scale below; BDF at the same rtol by up to 2.7e-9 (in eta_3_dot, the fastest
// mode), which depends on the tables' last bits and bent the finest ratio to 3.78 once
// (docs/performance.md, Data Program).
Eigen::VectorXd cvodeReference(const RunCase& c) {
  Problem s = buildCaseProblem(c);
  CvodeOptions o;
  o.rtol = 1e-13, o.atol = 1e-16, o.jacobian = JacobianKind::analytic, o.max_steps = 1000000;
  o.method = CvodeMethod::adams, o.stald = false;
  DriverOptions d;
  d.t0 = c.t0, d.t_final = c.t_final;
  const HybridResult r = runHybridCvode(*s.model, s.y0, o, d);
  EXPECT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_TRUE(std::none_of(r.events.begin(), r.events.end(), [](const EventRecord& e) { return e.kind != "breakpoint"; }));
  return r.y_end;
}

Eigen::VectorXd rkgFinal(const RunCase& c, double dt) {
  Problem s = buildCaseProblem(c);
  RkgOptions o;
  o.dt = dt, o.t_end = c.t_final;
  Eigen::VectorXd y = s.y0;
  runRkg(*s.model, c.t0, y, o);
  return y;
}

}  // namespace

TEST(RunRkg, CascadeVehicleConvergesAtFourthOrder) {
  const RunCase c = smallCase(SolverKind::Rkg, RkgCoefficients::Exact);
  const Eigen::VectorXd ref = cvodeReference(smallCase(SolverKind::Cvode, RkgCoefficients::Exact));
  // Error in the max norm of the state scaled by the reference's component magnitudes (floored at
  // 1e-3 of the largest, so that near-zero components do not dominate).
  const Eigen::ArrayXd scale = ref.cwiseAbs().array().max(1e-3 * ref.cwiseAbs().maxCoeff());
  std::vector<double> err;
  double dt = 0.008;
  for (int level = 0; level < 6; ++level, dt /= 2)
    err.push_back(((rkgFinal(c, dt) - ref).array().abs() / scale).maxCoeff());
  for (std::size_t n = 1; n < err.size(); ++n) {
    const double order = std::log2(err[n - 1] / err[n]);
    std::printf("dt %-10g error %-12.4e order %.3f\n", 0.008 / std::pow(2, n), err[n], order);
    EXPECT_NEAR(order, 4.0, 0.15) << "level " << n;
  }
  // The reference errs by ~1e-10 of the scale (see cvodeReference). The finest RKG error must stay
  // well above it for the ratio to count.
  EXPECT_GT(err.back(), 1e-10);
}
