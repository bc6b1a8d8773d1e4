// RKG coefficient modes `tables` and `exact` (equations-notes default 10, §4 caveat 3): interpolating
// the cascade K tables is not interpolating the Section 2 coefficients and eliminating. The
// difference vanishes at the nodes and is O(dt_table^2) between them.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"
#include "lvsim/solvers/rkg.hpp"
#include "support/closed_loop_vehicle.hpp"
#include "support/study_csv.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

// The synthetic vehicle's Data Program with its output nodes every `spacing` seconds over 0..100 s.
DataProgramResult dataProgram(double spacing) {
  VehicleDescription v = readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml");
  v.nodes.clear();
  const int n = static_cast<int>(std::lround(100.0 / spacing));
  for (int i = 0; i <= n; ++i) v.nodes.push_back(i * spacing);
  return runDataProgram(v, Variant::Resolved);
}

CoefficientTable tableOf(const DataProgramResult& r) {
  std::vector<double> times;
  for (const Section2& c : r.coefficients) times.push_back(c.t);
  CoefficientTable table(times, r.coefficients);
  table.setCascadeTables(r.cascade_free, r.cascade_locked);
  return table;
}

// All used cascade numbers of a set: K67..K163, C and Q.
std::vector<double> flatten(const CascadeCoefficients& k) {
  std::vector<double> out;
  for (int n = 0; n < 164; ++n)
    if (cascadeKUsed(n)) out.push_back(k.K[n]);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.push_back(k.C(j, i));
  for (int n = 1; n <= 9; ++n) out.push_back(k.Q[n]);
  return out;
}

// Largest difference over the free and locked sets, each number relative to its largest |value|
// over the nodes, at the mid-points of the node intervals in [t_a, t_b].
double midpointDifference(const DataProgramResult& r, double t_a, double t_b) {
  const CoefficientTable table = tableOf(r);
  double worst = 0;
  for (bool locked : {false, true}) {
    const auto& nodes = locked ? r.cascade_locked : r.cascade_free;
    std::vector<double> scale(flatten(nodes[0]).size(), 0.0);
    for (const auto& k : nodes) {
      const std::vector<double> f = flatten(k);
      for (std::size_t i = 0; i < f.size(); ++i) scale[i] = std::max(scale[i], std::abs(f[i]));
    }
    for (std::size_t m = 0; m + 1 < r.coefficients.size(); ++m) {
      const double t = 0.5 * (r.coefficients[m].t + r.coefficients[m + 1].t);
      if (t < t_a || t > t_b) continue;
      CascadeCoefficients tab;
      table.evaluateCascade(t, locked, tab);
      Section2 c;
      table.evaluate(t, c);
      const std::vector<double> a = flatten(tab), b = flatten(computeCascade(c, locked));
      for (std::size_t i = 0; i < a.size(); ++i)
        if (scale[i] > 0) worst = std::max(worst, std::abs(a[i] - b[i]) / scale[i]);
    }
  }
  return worst;
}

// The closed loop of test_run_rkg (calm, initial attitude and bending errors, stop not reached)
// over t0..t1 by RKG with either coefficient mode; peak collects max |y_i| over the grid.
Eigen::VectorXd flight(const DataProgramResult& r, AccelMethod accel, double t0, double t1, Eigen::ArrayXd& peak) {
  ControlConfig ctl;
  ctl.filters = syntheticFilters();
  ctl.gains = GainSchedule(constantGains(0.9, 0.69, 0.0, 0.0, 0.0));
  ClosedLoopOptions opt;
  opt.accel = accel;
  ClosedLoopVehicle v(tableOf(r), ctl, StopConfig{}, AeroConfig{}, Table1D({0.0}, {0.0}), opt);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
  y(kPhi) = 0.01, y(kEta) = 1e-3;
  RkgOptions o;
  o.dt = 2e-3, o.t_end = t1;
  peak = Eigen::ArrayXd::Zero(y.size());
  runRkg(v, t0, y, o, [&peak](double, const Eigen::VectorXd& ys, int, bool) { peak = peak.max(ys.array().abs()); });
  return y;
}

}  // namespace

// Window 40..60 s: the well-conditioned middle of the flight (cond A_se 5..10). Near t = 0..20 s
// and 70..90 s the slosh pivot A_se approaches singularity between nodes (cond > 300 at nodes):
// K ~ A_se^-1 has a near-pole there and linear interpolation of K fails at O(1) until the spacing
// resolves it (documented in docs/rkg-studies.md, not asserted).
TEST(TablesVsExact, KInterpolationDifferenceIsSecondOrderInTheSpacing) {
  StudyTable k_table{"tables_vs_exact_K", {"spacing", "K_difference"}, {}};
  StudyTable y_table{"tables_vs_exact_flight", {"spacing", "rigid_difference", "state_difference"}, {}};
  std::vector<double> dk, dy, dy_all;
  for (double spacing : {10.0, 5.0, 2.5, 1.25}) {
    const DataProgramResult r = dataProgram(spacing);
    dk.push_back(midpointDifference(r, 40, 60));
    Eigen::ArrayXd peak, unused;
    const Eigen::VectorXd exact = flight(r, AccelMethod::CascadeExact, 40, 45, peak);
    const Eigen::VectorXd tables = flight(r, AccelMethod::CascadeTables, 40, 45, unused);
    const Eigen::ArrayXd rel = (tables - exact).array().abs() / peak.max(1e-300);
    dy.push_back(std::max({rel(kBeta), rel(kY), rel(kPhi), rel(kDof + kBeta), rel(kDof + kY), rel(kDof + kPhi)}));
    dy_all.push_back(rel.maxCoeff());
    k_table.add({spacing, dk.back()});
    y_table.add({spacing, dy.back(), dy_all.back()});
  }
  k_table.print(), y_table.print();
  k_table.writeIfRequested(), y_table.writeIfRequested();
  for (std::size_t n = 1; n < dk.size(); ++n) {
    // K(c_mid) - (K(c_0) + K(c_1))/2 = -(h^2/8) c'^T K'' c' + O(h^4): second order, the
    // curvature of K along the coefficients' path. Measured 2.03, 1.98, 1.99.
    EXPECT_NEAR(std::log2(dk[n - 1] / dk[n]), 2.0, 0.3) << "spacing level " << n;
    // The trajectory integrates that forcing (zero at the nodes) through the closed loop, here the
    // rigid states (beta, Y, phi and rates) relative to their peaks: ~h^2 for the brief's 10, 5,
    // 2.5 s (measured 2.11, 1.95). The forcing repeats with period h, so the loop's response at
    // 2 pi/h enters; at 1.25 s (5 rad/s) the ratio falls to 0.86: reported, not asserted.
    if (n <= 2) {
      EXPECT_NEAR(std::log2(dy[n - 1] / dy[n]), 2.0, 0.6) << "spacing level " << n;
    }
  }
}
