// The CVODE path on the closed-loop vehicle (issue 4): frozen coefficients against the exact
// linear solution, and the gimbal stop against an independent event-located reference.
#include <gtest/gtest.h>

#include "lvsim/solvers/hybrid_driver.hpp"
#include "support/closed_loop_vehicle.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

struct Recorder : Observer {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> y;
  std::vector<int> mode;
  void sample(double ts, const Eigen::VectorXd& ys, int m, bool) override {
    t.push_back(ts), y.push_back(ys), mode.push_back(m);
  }
};

CvodeOptions tight(CvodeMethod method) {
  CvodeOptions o;
  o.method = method;
  o.rtol = 1e-12;
  o.atol = 1e-16;
  o.jacobian = JacobianKind::analytic;
  o.max_steps = 100000;
  return o;
}

}  // namespace

TEST(RunCvode, FrozenCoefficientsMatchTheExactLinearSolution) {
  // Constant tables and wind, stop not reached: y' = J y + b exactly, solved by the augmented
  // matrix exponential. At rtol 1e-12 the global error of BDF/Adams stays within ~1e-10 of the
  // state's peak over 2 s (tens of local-error-controlled steps per oscillation): 1e-8 has margin.
  std::mt19937_64 rng(404);
  for (const Case& k : {Case{}, Case{ControlOption::One, NotchOption::B}, Case{ControlOption::One, NotchOption::C},
                        Case{ControlOption::Two}}) {
    for (CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
      ClosedLoopVehicle v = makeVehicle(k);
      std::uniform_real_distribution<double> u(-1e-3, 1e-3);
      Eigen::VectorXd y0(v.size());
      for (int i = 0; i < v.size(); ++i) y0(i) = u(rng);
      const Linearization L = v.linearize(0.0, y0.data());
      DriverOptions d;
      d.t0 = 0, d.t_final = 2.0, d.dt_out = 0.1;
      Recorder rec;
      const HybridResult r = runHybridCvode(v, y0, tight(method), d, &rec);
      ASSERT_EQ(r.status, RunStatus::ok) << r.message;
      ASSERT_TRUE(r.events.empty());
      std::vector<Eigen::VectorXd> exact;
      Eigen::VectorXd peak = Eigen::VectorXd::Zero(v.size());
      for (double t : rec.t) {
        exact.push_back(affineSolution(L.J, L.b, y0, t));
        peak = peak.cwiseMax(exact.back().cwiseAbs());
      }
      for (std::size_t n = 0; n < rec.t.size(); ++n)
        for (int i = 0; i < v.size(); ++i)
          ASSERT_LE(std::abs(rec.y[n](i) - exact[n](i)), 1e-8 * peak(i))
              << v.stateNames()[i] << " t " << rec.t[n] << " option " << int(k.option) << " notch " << int(k.notch);
    }
  }
}

TEST(RunCvode, StopContactAndReleaseMatchAnIndependentReference) {
  // Driven hard into the stop (0.15 rad attitude error at q = 35 kPa). Reference: classical RK4 at
  // h = 1e-4 s with bisection of each crossing to 1e-13 s (support/closed_loop_vehicle.hpp), whose
  // global error in the event times is ~(h omega)^4 relative, below 1e-10 s here.
  Case k;
  k.q = 3.5e4, k.alpha_w = 0.05;
  ClosedLoopVehicle ref = makeVehicle(k), v = makeVehicle(k);
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(v.size());
  y0(kPhi) = 0.15;
  const HybridRun expected = runHybrid(ref, y0, 2.0, 1e-4);

  DriverOptions d;
  d.t0 = 0, d.t_final = 2.0, d.dt_out = 1e-3;
  Recorder rec;
  const HybridResult r = runHybridCvode(v, y0, tight(CvodeMethod::bdf), d, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  std::vector<EventRecord> events;
  for (const EventRecord& e : r.events)
    if (e.kind != "breakpoint") events.push_back(e);
  ASSERT_EQ(events.size(), expected.events.size());  // exactly the physics' events: no chattering
  for (std::size_t n = 0; n < events.size(); ++n) {
    EXPECT_EQ(events[n].kind, expected.events[n].kind);
    EXPECT_NEAR(events[n].t, expected.events[n].t, 1e-9) << events[n].kind;
  }
  for (std::size_t n = 0; n < rec.t.size(); ++n) {
    EXPECT_LE(std::abs(rec.y[n](kBeta)), kBetaMax + 1e-12) << rec.t[n];
    if (rec.mode[n] != 0) {
      EXPECT_EQ(std::abs(rec.y[n](kBeta)), kBetaMax);
      EXPECT_EQ(rec.y[n](kDof + kBeta), 0.0);
    }
  }
  // Release where the free acceleration changes sign, checked on the model directly.
  for (const EventRecord& e : events)
    if (e.kind == "release") {
      const int s = e.mode_before;
      EXPECT_NEAR(v.freeGimbalAcceleration(e.t, e.y_before.data(), s), 0.0, 1e-6);
      std::size_t last = 0;  // the last stuck grid sample before the release
      for (std::size_t n = 0; n < rec.t.size() && rec.t[n] < e.t - 1e-6; ++n)
        if (rec.mode[n] == s) last = n;
      ASSERT_EQ(rec.mode[last], s);
      EXPECT_GT(s * v.freeGimbalAcceleration(rec.t[last], rec.y[last].data(), s), 0.0);
    }
}
