// The three RKG stop rules against an event-located CVODE solution (issue 5, equations-notes §5):
// held converges at first order, located at fourth, and the literal 1967 clamp not at all.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/rkg.hpp"
#include "support/closed_loop_vehicle.hpp"
#include "support/study_csv.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

// Driven hard into the stop as in test_run_cvode: a 0.15 rad attitude error at q = 35 kPa, on the
// cascade acceleration path that RKG uses.
Case stopCase(AccelMethod accel) {
  Case k;
  k.q = 3.5e4, k.alpha_w = 0.05, k.accel = accel;
  return k;
}

ClosedLoopVehicle vehicle(AccelMethod accel, StopRule rule = StopRule::held) {
  StopConfig stop;
  stop.rule = rule;
  return makeVehicle(stopCase(accel), stop);
}

struct Reference {
  Eigen::VectorXd y_end;
  std::vector<EventRecord> events;  // stop events only
  std::vector<double> t;            // samples every 1 ms
  std::vector<Eigen::VectorXd> y;
  std::vector<int> mode;
  Eigen::ArrayXd peak;              // max |y_i| over the samples (the state's scale)
};

struct Recorder : Observer {
  Reference* ref;
  explicit Recorder(Reference* r) : ref(r) {}
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event) override {
    if (is_event) return;
    ref->t.push_back(t), ref->y.push_back(y), ref->mode.push_back(mode);
  }
};

// CVODE (BDF, rtol 1e-13) with contact and release located as roots, on the LU path (independent
// of the cascade). rtol 1e-13 keeps its error (~1e-11 of the scale, test_run_rkg) below the
// finest `located` error used for an order.
Reference cvode(const Eigen::VectorXd& y0, double t0, double t1) {
  ClosedLoopVehicle v = vehicle(AccelMethod::LU);
  CvodeOptions o;
  o.rtol = 1e-13, o.atol = 1e-16, o.jacobian = JacobianKind::analytic, o.max_steps = 1000000;
  DriverOptions d;
  d.t0 = t0, d.t_final = t1, d.dt_out = 1e-3;
  Reference ref;
  Recorder rec(&ref);
  const HybridResult r = runHybridCvode(v, y0, o, d, &rec);
  EXPECT_EQ(r.status, RunStatus::ok) << r.message;
  ref.y_end = r.y_end;
  for (const EventRecord& e : r.events)
    if (e.kind != "breakpoint") ref.events.push_back(e);
  ref.peak = Eigen::ArrayXd::Zero(y0.size());
  for (const Eigen::VectorXd& y : ref.y) ref.peak = ref.peak.max(y.array().abs());
  ref.peak = ref.peak.max(1e-300);
  return ref;
}

Eigen::VectorXd rkg(StopRule rule, const Eigen::VectorXd& y0, double t0, double t1, double dt) {
  ClosedLoopVehicle v = vehicle(AccelMethod::CascadeExact, rule);
  RkgOptions o;
  o.dt = dt, o.t_end = t1, o.rule = rule;
  Eigen::VectorXd y = y0;
  runRkg(v, t0, y, o);
  return y;
}

// Whole-state error, each component relative to its peak over the reference run.
double error(const Eigen::VectorXd& y, const Reference& ref) {
  return ((y - ref.y_end).array().abs() / ref.peak).maxCoeff();
}

Eigen::VectorXd initialState() {
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(vehicle(AccelMethod::LU).size());
  y0(kPhi) = 0.15;
  return y0;
}

const double kDt0 = 2e-3;
const int kLevels = 6;  // dt = 2e-3 ... 2e-3/32

}  // namespace

// The contact falls at an arbitrary fraction of each grid's step, so the held delay (and error)
// jumps erratically from level to level. Starting every run from the reference state 32 coarse
// steps (a multiple of every dt) plus 1 us before the contact puts the contact 1 us after a grid
// point of every level: the held delay is then dt - 1 us at each level, a clean first-order sequence.
TEST(RkgStopRules, HeldFirstOrderLocatedFourthClampDoesNotConverge) {
  const Eigen::VectorXd y0 = initialState();
  const double t_c = cvode(y0, 0, 0.3).events.at(0).t;
  const double t_s = t_c - 1e-6 - 32 * kDt0, t1 = t_s + 0.8;  // t1: 0.3 s after the release
  const Eigen::VectorXd y_s = cvode(y0, 0, t_s).y_end;
  const Reference ref = cvode(y_s, t_s, t1);
  ASSERT_EQ(ref.events.size(), 2u);
  EXPECT_EQ(ref.events[0].kind, "stick_pos");
  EXPECT_EQ(ref.events[1].kind, "release");
  EXPECT_LT(ref.events[1].t, t1 - 0.2);

  StudyTable table{"stop_rules", {"dt", "held", "located", "clamp1967", "held_phidot", "located_phidot", "clamp1967_phidot"}, {}};
  std::vector<double> held, located, clamp, clamp_rate;
  double dt = kDt0;
  for (int level = 0; level < kLevels; ++level, dt /= 2) {
    std::vector<double> row{dt}, rate;
    for (StopRule rule : {StopRule::held, StopRule::located, StopRule::clamp1967}) {
      const Eigen::VectorXd y = rkg(rule, y_s, t_s, t1, dt);
      row.push_back(error(y, ref));
      rate.push_back(std::abs(y(kDof + kPhi) - ref.y_end(kDof + kPhi)) / ref.peak(kDof + kPhi));
    }
    held.push_back(row[1]), located.push_back(row[2]), clamp.push_back(row[3]), clamp_rate.push_back(rate[2]);
    row.insert(row.end(), rate.begin(), rate.end());
    table.add(row);
  }
  table.print();
  table.writeIfRequested();
  for (int n = 1; n < kLevels; ++n) {
    // held: O(dt) from the contact handled one (nearly full) step late (notes §5); the release's
    // delay costs only O(dt^2), since beta leaves the stop C1. Measured 1.02-1.11.
    EXPECT_NEAR(std::log2(held[n - 1] / held[n]), 1.05, 0.25) << "held, level " << n;
    // located: fourth order through both events (docs/rkg.md). The finest two levels reach the
    // reference's own error, ~5e-10 of the peak in the least-excited component (eta_3'), so the
    // order is checked down to dt = 2.5e-4 (errors > 4e-9).
    if (n <= 3) {
      EXPECT_GE(std::log2(located[n - 1] / located[n]), 3.0) << "located, level " << n;
    }
  }
  EXPECT_LT(located.back(), 1e-9);  // and it converges to the reference, to its error
  // clamp1967: converges to another system (the phantom reaction C_E beta''_free h per step
  // accumulates over the stuck time). Its error stays O(1) of the state's peak, and halving dt
  // changes it by < 1 % (a converging scheme of order >= 1 would halve it).
  EXPECT_GT(clamp.back(), 0.5);
  EXPECT_GT(clamp_rate.back(), 0.1);  // the pitch rate alone: > 10 % of its peak
  EXPECT_NEAR(clamp[kLevels - 2] / clamp.back(), 1.0, 0.01);
}
