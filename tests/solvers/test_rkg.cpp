#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <vector>

#include "lvsim/solvers/rkg.hpp"
#include "support/rkg_fixtures.hpp"

using namespace lvsim;
using lvsim::test::exactHybrid;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

RkgRhs rhsOf(HybridOde& m) {
  return [&m](double t, const double* y, double* yd) { m.rhs(t, y, yd); };
}

// MFEM test_ode.cpp style table; returns the observed orders log2(e_{k-1}/e_k).
std::vector<double> printOrders(const char* title, const std::vector<double>& dts,
                                const std::vector<double>& errs) {
  std::printf("%s\n%12s %14s %10s %8s\n", title, "dt", "Error", "Ratio", "Order");
  std::vector<double> orders;
  for (size_t k = 0; k < errs.size(); ++k) {
    if (k == 0) {
      std::printf("%12.6g %14.6e\n", dts[k], errs[k]);
      continue;
    }
    const double ratio = errs[k - 1] / errs[k];
    orders.push_back(std::log2(ratio));
    std::printf("%12.6g %14.6e %10.4f %8.4f\n", dts[k], errs[k], ratio, orders.back());
  }
  return orders;
}

std::vector<double> halvings(double dt0, int levels) {
  std::vector<double> dts;
  for (int k = 0; k < levels; ++k) dts.push_back(std::ldexp(dt0, -k));
  return dts;
}

double relDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / b.lpNorm<Eigen::Infinity>();
}

}  // namespace

// ---------------------------------------------------------------- the two forms of Gill's method

TEST(RkgStepper, GillRegisterFormMatchesButcherTableauPerStep) {
  // Both forms evaluate the same stage polynomial; they differ only in the order of rounding,
  // a few ulps of |y| per step (measured ~2e-16). 1e-13 is the brief's bound.
  test::SmoothOde m;
  RkgStepper gill(4, RkgForm::gill), butcher(4, RkgForm::butcher);
  Eigen::VectorXd y(4);
  y << 0.3, -0.2, 2.5, 0.4;  // pendulum far from linear
  double worst = 0;
  const double h = 0.01;
  for (int n = 0; n < 2000; ++n) {
    Eigen::VectorXd yb = y;
    butcher.step(rhsOf(m), n * h, h, yb);
    gill.step(rhsOf(m), n * h, h, y);  // carries its register from step to step
    worst = std::max(worst, relDiff(y, yb));
  }
  std::printf("worst per-step relative difference %.3e\n", worst);
  EXPECT_LE(worst, 1e-13);
  EXPECT_GT(worst, 0.0);  // the forms do differ in floating point
}

TEST(RkgStepper, FormsStayAtRoundingOverManySteps) {
  // 10^4 steps of the same problem from the same start. Per-step rounding differences (~1 eps,
  // previous test) add up at most linearly, N eps; the pendulum's amplitude-dependent period
  // also turns each into a phase drift that grows over the 100 s run, allowed for by a factor
  // 10: bound 10 N eps = 1e5 eps (measured 1.0e4 eps).
  test::SmoothOde m;
  RkgStepper gill(4, RkgForm::gill), butcher(4, RkgForm::butcher);
  Eigen::VectorXd yg(4), yb;
  yg << 0.3, -0.2, 2.5, 0.4;
  yb = yg;
  const double h = 0.01;
  for (int n = 0; n < 10000; ++n) {
    gill.step(rhsOf(m), n * h, h, yg);
    butcher.step(rhsOf(m), n * h, h, yb);
  }
  const double d = relDiff(yg, yb);
  std::printf("relative difference after 1e4 steps %.3e (= %.1f eps)\n", d, d / kEps);
  EXPECT_LE(d, 1e5 * kEps);
}

TEST(RkgStepper, GillRegisterCompensatesRoundOff) {
  // y' = 1 from y = 1 with h = 1e-4 (not a binary fraction): every step adds h to a y of order
  // 10, losing up to ulp(y)/2 per step in the Butcher form, which therefore drifts by many ulps
  // over 1e5 steps. Gill's register carries the stored rounding into the next step, so the
  // compensated result stays within a couple of ulps of the exact 1 + N h.
  RkgRhs one = [](double, const double*, double* yd) { yd[0] = 1.0; };
  const double h = 1e-4;
  const long N = 100000;
  RkgStepper gill(1, RkgForm::gill), butcher(1, RkgForm::butcher);
  Eigen::VectorXd yg = Eigen::VectorXd::Constant(1, 1.0), yb = yg;
  for (long n = 0; n < N; ++n) {
    gill.step(one, 0, h, yg);
    butcher.step(one, 0, h, yb);
  }
  const long double exact = 1.0L + static_cast<long double>(N) * static_cast<long double>(h);
  const double ulp = std::nextafter(11.0, 12.0) - 11.0;
  const double eg = static_cast<double>(std::fabs(yg(0) - exact)) / ulp;
  const double eb = static_cast<double>(std::fabs(yb(0) - exact)) / ulp;
  std::printf("y' = 1, 1e5 steps: error gill %.2f ulp, butcher %.2f ulp\n", eg, eb);
  EXPECT_LE(eg, 2.0);
  EXPECT_GT(eb, 10 * std::max(eg, 1.0));
}

// ---------------------------------------------------------------- order and stability

TEST(RkgDriver, ObservedOrderFourOnForcedOscillator) {
  // Forced damped oscillator, exact solution by matrix exponential + particular solution; dt
  // halved over 6 levels; RKG is fourth order, so log2 of the error ratio -> 4 (the brief's
  // tolerance 0.15; the finest error ~1e-11 is far above rounding).
  for (RkgForm form : {RkgForm::gill, RkgForm::butcher}) {
    test::Stop1Dof m;  // mode 0 without stop: a plain forced oscillator
    m.x_max = 1e9;
    m.w = 2.0;
    m.zeta = 0.1;
    m.U = 1.0;
    m.Omega = 3.0;
    Eigen::VectorXd y0(2);
    y0 << 0.5, -0.3;
    const double t_end = 4.0;
    const Eigen::VectorXd exact = m.flow(0, y0, t_end);
    const auto dts = halvings(0.2, 6);
    std::vector<double> errs;
    for (double dt : dts) {
      RkgOptions opt;
      opt.dt = dt;
      opt.t_end = t_end;
      opt.form = form;
      Eigen::VectorXd y = y0;
      const StatMap st = runRkg(m, 0, y, opt);
      EXPECT_EQ(st.at("steps"), std::round(t_end / dt));
      EXPECT_EQ(st.at("rhs_evals"), 4 * st.at("steps"));
      errs.push_back((y - exact).lpNorm<Eigen::Infinity>());
    }
    const auto orders = printOrders(form == RkgForm::gill ? "RKG (gill) forced oscillator"
                                                          : "RKG (butcher) forced oscillator",
                                    dts, errs);
    for (size_t k = 1; k < orders.size(); ++k) EXPECT_NEAR(orders[k], 4.0, 0.15) << "level " << k;
  }
}

TEST(RkgStepper, AmplificationIsTheDegreeFourTaylorPolynomial) {
  // For y' = lambda y one step multiplies by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = h lambda.
  // The 2x2 oscillator with lambda = w(-zeta +- j sqrt(1 - zeta^2)) has a one-step matrix with
  // eigenvalues R(z), R(conj z); its spectral radius must equal |R(z)| to rounding (1e-13 rel.).
  auto R = [](std::complex<double> z) { return 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0; };
  for (double zeta : {0.0, 0.005, 0.1, 0.5}) {
    for (double hw = 0.1; hw <= 3.5; hw += 0.1) {
      const double w = 1.0, h = hw / w;
      RkgRhs f = [&](double, const double* y, double* yd) {
        yd[0] = y[1];
        yd[1] = -w * w * y[0] - 2 * zeta * w * y[1];
      };
      Eigen::Matrix2d S;
      for (int j = 0; j < 2; ++j) {
        RkgStepper st(2);
        Eigen::VectorXd y = Eigen::Vector2d::Unit(j);
        st.step(f, 0, h, y);
        S.col(j) = y;
      }
      const double rho = S.eigenvalues().cwiseAbs().maxCoeff();
      const std::complex<double> z = h * w * std::complex<double>(-zeta, std::sqrt(1 - zeta * zeta));
      EXPECT_NEAR(rho, std::abs(R(z)), 1e-13 * std::abs(R(z))) << "zeta " << zeta << " h|l| " << hw;
      if (zeta == 0.0) {
        // |R(iy)|^2 = 1 - y^6/72 + y^8/576 <= 1 exactly for y <= 2 sqrt(2) = 2.828.
        if (hw <= 2.6 + 1e-12) {
          EXPECT_LE(std::abs(R(z)), 1.0);
        }
        if (hw >= 2.85) {
          EXPECT_GT(std::abs(R(z)), 1.0);
        }
      }
    }
  }
}

TEST(RkgStepper, UndampedOscillatorStableAt2p6UnstableAt2p9) {
  // Repeated steps: at h w = 2.6 |R| = 0.967, the amplitude decays; at 2.9 |R| = 1.085 and 200
  // steps grow it by 1.085^200 ~ 1e7.
  auto run = [](double hw) {
    RkgRhs f = [](double, const double* y, double* yd) {
      yd[0] = y[1];
      yd[1] = -y[0];
    };
    RkgStepper st(2);
    Eigen::VectorXd y = Eigen::Vector2d(1, 0);
    for (int n = 0; n < 200; ++n) st.step(f, 0, hw, y);
    return y.norm();
  };
  EXPECT_LT(run(2.6), 1.0);
  EXPECT_GT(run(2.9), 1e6);
}

// ---------------------------------------------------------------- breakpoints and output

namespace {

// y0' = +1 before t_b, -2 after (right-continuous); y1' = t. RKG integrates both exactly if its
// steps land on t_b and the last stage of the landing step sees the left limit.
class StepForcing : public HybridOde {
 public:
  std::vector<double> bps;
  bool report = true;
  std::vector<double> stage_times;
  int size() const override { return 2; }
  double slope(double t) const {
    int n = 0;
    for (double b : bps) n += t >= b;
    return n % 2 ? -2.0 : 1.0;
  }
  void rhs(double t, const double* y, double* yd) override {
    (void)y;
    stage_times.push_back(t);
    yd[0] = slope(t);
    yd[1] = t;
  }
  std::vector<double> breakpoints(double t0, double t1) const override {
    std::vector<double> out;
    if (report)
      for (double b : bps)
        if (b > t0 && b <= t1) out.push_back(b);
    return out;
  }
  std::vector<std::string> stateNames() const override { return {"y0", "y1"}; }
  double exact0(double t) const {  // integral of slope from 0
    double y = 0, a = 0;
    for (double b : bps) {
      if (b >= t) break;
      y += slope(a) * (b - a);
      a = b;
    }
    return y + slope(a) * (t - a);
  }
};

}  // namespace

TEST(RkgDriver, LandsExactlyOnBreakpoints) {
  StepForcing m;
  m.bps = {0.3337, 0.5, 0.7071};  // 0.5 is a grid point within rounding (50 * 0.01)
  RkgOptions opt;
  opt.dt = 0.01;
  opt.t_end = 1.0;
  std::vector<double> ts;
  Eigen::VectorXd y = Eigen::Vector2d::Zero();
  const StatMap st = runRkg(m, 0, y, opt, [&](double t, const Eigen::VectorXd&, int, bool) { ts.push_back(t); });
  // Piecewise-constant and linear slopes: RKG is exact up to rounding (~100 steps x eps).
  EXPECT_NEAR(y(0), m.exact0(1.0), 1e-13);
  EXPECT_NEAR(y(1), 0.5, 1e-13);
  EXPECT_EQ(st.at("breakpoints"), 3);
  EXPECT_EQ(st.at("steps"), 100 + 2);  // two off-grid breakpoints split a step each; 0.5 replaces one
  for (double b : m.bps) {
    // a step starts exactly at b and the step ending there evaluated its last stage just below
    EXPECT_NE(std::find(m.stage_times.begin(), m.stage_times.end(), b), m.stage_times.end()) << b;
    const double below = std::nextafter(b, 0.0);
    EXPECT_NE(std::find(m.stage_times.begin(), m.stage_times.end(), below), m.stage_times.end()) << b;
  }
  EXPECT_EQ(ts.size(), 101u);  // t0 and every grid point; no extra samples at breakpoints
  EXPECT_EQ(ts.back(), 1.0);

  // Control: the same model with its breakpoints hidden steps across them with an O(dt) error.
  StepForcing blind = m;
  blind.report = false;
  Eigen::VectorXd yb = Eigen::Vector2d::Zero();
  runRkg(blind, 0, yb, opt);
  EXPECT_GT(std::abs(yb(0) - m.exact0(1.0)), 1e-4);
}

TEST(RkgDriver, OutputGridAndOptionErrors) {
  StepForcing m;
  RkgOptions opt;
  opt.dt = 0.01;
  opt.t_end = 1.005;  // not on the grid: the last step is shortened to land on t_end
  opt.output_dt = 0.05;
  std::vector<double> ts;
  Eigen::VectorXd y = Eigen::Vector2d::Zero();
  runRkg(m, 0, y, opt, [&](double t, const Eigen::VectorXd&, int, bool) { ts.push_back(t); });
  ASSERT_EQ(ts.size(), 22u);  // 0, 0.05, ..., 1.0 and t_end
  EXPECT_NEAR(ts[1], 0.05, 1e-15);
  EXPECT_EQ(ts.back(), 1.005);
  EXPECT_NEAR(y(1), 0.5 * 1.005 * 1.005, 1e-13);

  RkgOptions bad = opt;
  bad.output_dt = 0.025;
  EXPECT_THROW(runRkg(m, 0, y, bad), std::invalid_argument);
  bad = opt;
  bad.dt = -1;
  EXPECT_THROW(runRkg(m, 0, y, bad), std::invalid_argument);
  bad = opt;
  bad.t_end = 0;
  EXPECT_THROW(runRkg(m, 0, y, bad), std::invalid_argument);
  Eigen::VectorXd wrong(3);
  wrong.setZero();
  EXPECT_THROW(runRkg(m, 0, wrong, opt), std::invalid_argument);
  EXPECT_THROW(parseStopRule("clamp"), std::invalid_argument);
  EXPECT_EQ(parseStopRule("1967-clamp"), StopRule::clamp1967);
  EXPECT_EQ(toString(parseStopRule("located")), "located");
}

namespace {

// A model that never settles: every checkModeExit switches again.
class Chatter : public HybridOde {
 public:
  int m_ = 0;
  int size() const override { return 1; }
  void rhs(double, const double*, double* yd) override { yd[0] = 0; }
  int mode() const override { return m_; }
  bool checkModeExit(double, Eigen::VectorXd&, EventRecord&) override {
    m_ = 1 - m_;
    return true;
  }
  std::vector<std::string> stateNames() const override { return {"y"}; }
};

}  // namespace

TEST(RkgDriver, ChatterHitsTheGuard) {
  Chatter m;
  RkgOptions opt;
  opt.dt = 0.1;
  opt.t_end = 1;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(runRkg(m, 0, y, opt), std::runtime_error);
}

// ---------------------------------------------------------------- the stop rules

namespace {

struct RunResult {
  Eigen::VectorXd y;
  std::vector<EventRecord> events;
  int event_samples = 0;
  StatMap stats;
};

template <class Model>
RunResult runRule(Model m, const Eigen::VectorXd& y0, double t_end, double dt, StopRule rule) {
  RkgOptions opt;
  opt.dt = dt;
  opt.t_end = t_end;
  opt.rule = rule;
  RunResult r;
  r.y = y0;
  r.stats = runRkg(m, 0, r.y, opt,
         [&](double, const Eigen::VectorXd&, int, bool ev) { r.event_samples += ev; },
         [&](const EventRecord& ev) { r.events.push_back(ev); });
  return r;
}

// Graze: the steady-state response rises through +x_max at t_s = 1/4 + 2^-20 (just after a
// point of every grid, so the held rule's detection delay is ~dt at every level and the error
// ratios are clean) while u < x_max: contact, x' = 0, the free acceleration points inside, free.
struct GrazeCase {
  test::Stop1Dof m;
  Eigen::VectorXd y0;
  double t_s = 0.25 + std::ldexp(1.0, -20), t_end = 0.6;
  GrazeCase() {
    m.Omega = 0.6 * m.w;
    y0 = test::alignCrossing(m, 0, m.x_max, t_s);
  }
};

// Stick and release: stuck from contact until u falls back to x_max at t_r = 1 + 2^-20.
struct StickCase {
  test::Stop1Dof m;
  Eigen::VectorXd y0;
  double t_r = 1.0 + std::ldexp(1.0, -20), t_end = 1.4;
  StickCase() {
    m.zeta = 0.5;
    m.U = 0.3;
    m.Omega = 0.5 * m.w;
    m.phi0 = M_PI - std::asin(m.x_max / m.U) - m.Omega * t_r;
    y0 = m.particular(0.0);
  }
};

}  // namespace

TEST(RkgStopFixtures, ReferenceSolutionsHaveTheDesignedEvents) {
  // The exact reference must see the designed scenario, else the order studies mean nothing.
  GrazeCase g;
  std::vector<EventRecord> ev;
  exactHybrid(g.m, 0, g.y0, g.t_end, &ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, "stick_pos");
  EXPECT_EQ(ev[1].kind, "graze");
  EXPECT_NEAR(ev[0].t, g.t_s, 1e-13);
  StickCase s;
  ev.clear();
  exactHybrid(s.m, 0, s.y0, s.t_end, &ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, "stick_pos");
  EXPECT_EQ(ev[1].kind, "release");
  EXPECT_NEAR(ev[1].t, s.t_r, 1e-13);
}

template <class Case>
void orderStudy(const char* name, StopRule rule, double expected, double tol) {
  Case c;
  const Eigen::VectorXd exact = exactHybrid(c.m, 0, c.y0, c.t_end);
  const auto dts = halvings(std::ldexp(1.0, -5), 6);
  std::vector<double> errs;
  for (double dt : dts) {
    const RunResult r = runRule(c.m, c.y0, c.t_end, dt, rule);
    errs.push_back((r.y - exact).lpNorm<Eigen::Infinity>());
  }
  const std::string title = std::string(name) + ", rule " + toString(rule);
  const auto orders = printOrders(title.c_str(), dts, errs);
  for (size_t k = 2; k < orders.size(); ++k) EXPECT_NEAR(orders[k], expected, tol) << title << " level " << k;
}

TEST(RkgStopRules, GrazeHeldIsFirstOrder) {
  // held handles the contact at the first step end after it: the state there is reset to
  // (x_max, 0) although the exact solution has left the stop with x' = a_free delta, delta ~ dt:
  // an O(dt) velocity error, first order.
  orderStudy<GrazeCase>("1-DOF graze", StopRule::held, 1.0, 0.15);
}

TEST(RkgStopRules, GrazeLocatedIsFourthOrder) {
  // located places the contact on the RKG trajectory to 1e-12 of the step; what remains is the
  // RKG error of the smooth pieces, fourth order.
  orderStudy<GrazeCase>("1-DOF graze", StopRule::located, 4.0, 0.3);
}

TEST(RkgStopRules, StickReleaseHeldIsSecondOrder) {
  // On the stop the 1-DOF state is (x_max, 0) whatever the contact time, and the release is C1
  // (a_free = 0 there, the jerk points inside): a release delay delta leaves an error of
  // O(delta^2) in x', so held is second order here, not first.
  orderStudy<StickCase>("1-DOF stick/release", StopRule::held, 2.0, 0.15);
}

TEST(RkgStopRules, StickReleaseLocatedIsFourthOrder) {
  orderStudy<StickCase>("1-DOF stick/release", StopRule::located, 4.0, 0.3);
}

TEST(RkgStopRules, HeldEventTimesTrailTheExactOnesByLessThanAStep) {
  GrazeCase c;
  const double dt = 1.0 / 64;
  const RunResult held = runRule(c.m, c.y0, c.t_end, dt, StopRule::held);
  const RunResult loc = runRule(c.m, c.y0, c.t_end, dt, StopRule::located);
  ASSERT_EQ(held.events.size(), 2u);
  ASSERT_EQ(loc.events.size(), 2u);
  EXPECT_EQ(held.event_samples, 3);  // before contact, after contact, after the graze
  EXPECT_GT(held.events[0].t, c.t_s);
  EXPECT_LE(held.events[0].t, c.t_s + dt);
  EXPECT_EQ(held.events[0].t, 0.25 + dt);  // on the grid
  // located: the contact time is the root on the RKG trajectory; its position error at
  // dt = 1/64 is ~1e-9 m (the graze order study), over a contact speed of ~0.4 m/s a time error
  // of a few 1e-9 s: 1e-8 bounds it.
  std::printf("located contact time error at dt = 1/64: %.3e s\n", loc.events[0].t - c.t_s);
  EXPECT_NEAR(loc.events[0].t, c.t_s, 1e-8);
  EXPECT_EQ(loc.events[0].y_after(0), c.m.x_max);
  EXPECT_EQ(loc.events[0].y_after(1), 0.0);
}

// ---------------------------------------------------------------- 2-DOF: the phantom reaction

namespace {

// The engine's steady state rises through +beta_max at t_s = 1/4 + 2^-20 and sticks (the actuator
// command A_act = 0.2 rad lies beyond the 0.09 rad stop); released when beta''_free turns inward.
struct GimbalCase {
  test::Gimbal2Dof m;
  Eigen::VectorXd y0;
  double t_s = 0.25 + std::ldexp(1.0, -20), t_end = 1.2;
  explicit GimbalCase(bool momentum = true) {
    m.momentum_impact = momentum;
    m.Omega = 2 * M_PI * 0.5;
    y0 = test::alignCrossing(m, 1, m.beta_max, t_s);
  }
};

}  // namespace

TEST(RkgGimbal2Dof, ReferenceSticksAtTheDesignedTimeAndReleases) {
  GimbalCase c;
  std::vector<EventRecord> ev;
  exactHybrid(c.m, 0, c.y0, c.t_end, &ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, "stick_pos");
  EXPECT_NEAR(ev[0].t, c.t_s, 1e-13);
  EXPECT_EQ(ev[1].kind, "release");
}

TEST(RkgGimbal2Dof, HeldIsFirstOrderLocatedFourth) {
  // With memory in the vehicle the held rule's contact delay matters at first order: during the
  // delay the vehicle keeps its pre-impact rate instead of the post-impact one, an O(dt) error
  // in phi that the rest of the run carries.
  GimbalCase c;
  const Eigen::VectorXd exact = exactHybrid(c.m, 0, c.y0, c.t_end);
  const auto dts = halvings(std::ldexp(1.0, -5), 6);
  std::vector<double> eh, el;
  for (double dt : dts) {
    eh.push_back((runRule(c.m, c.y0, c.t_end, dt, StopRule::held).y - exact).lpNorm<Eigen::Infinity>());
    el.push_back((runRule(c.m, c.y0, c.t_end, dt, StopRule::located).y - exact).lpNorm<Eigen::Infinity>());
  }
  const auto oh = printOrders("2-DOF gimbal, held", dts, eh);
  const auto ol = printOrders("2-DOF gimbal, located", dts, el);
  for (size_t k = 2; k < oh.size(); ++k) EXPECT_NEAR(oh[k], 1.0, 0.15) << k;
  for (size_t k = 2; k < ol.size(); ++k) EXPECT_NEAR(ol[k], 4.0, 0.3) << k;
}

TEST(RkgGimbal2Dof, LiteralClampLeavesAPhantomReactionThatDoesNotVanish) {
  // Reference: the event-driven system with the seed impact law (beta' = 0 only), which is what
  // the literal clamp does at its first clamp. The free equations conserve p_phi = (M q')_phi
  // (no external torque: k_v = c_v = 0) and so does the stuck system; the clamp instead zeroes
  // beta' after every step, each time destroying I_E beta''_free h of momentum. The limit is
  // dp = -I_E int beta''_free dt over the stuck interval, beta''_free = tau (1/I_E + 1/I_v),
  // tau = -k_E (beta_max - beta_A(t)): O(1), independent of dt.
  GimbalCase ref_case(false);
  std::vector<EventRecord> ev;
  const Eigen::VectorXd exact = exactHybrid(ref_case.m, 0, ref_case.y0, ref_case.t_end, &ev);
  ASSERT_EQ(ev.size(), 2u);
  const test::Gimbal2Dof& g = ref_case.m;
  const double ts = ev[0].t, tr = ev[1].t;
  const double int_tau = -g.k_E * (g.beta_max * (tr - ts) +
                                   g.A_act / g.Omega *
                                       (std::cos(g.Omega * tr + g.phi0) - std::cos(g.Omega * ts + g.phi0)));
  const double dp_pred = -(1 + g.I_E / g.I_v) * int_tau;
  GimbalCase clamp_case(false);
  clamp_case.m.clamp = true;
  const auto dts = halvings(std::ldexp(1.0, -5), 6);
  std::vector<double> dev, ephi;
  double dp = 0;
  std::printf("2-DOF literal clamp: predicted phantom dp_phi = %.6f (p_phi exact %.6f)\n", dp_pred,
              g.p_phi(exact));
  for (double dt : dts) {
    const RunResult r = runRule(clamp_case.m, clamp_case.y0, clamp_case.t_end, dt, StopRule::clamp1967);
    EXPECT_TRUE(r.events.empty());
    EXPECT_GT(r.stats.at("post_step_changes"), 0);
    dp = g.p_phi(r.y) - g.p_phi(exact);
    ephi.push_back(std::abs(r.y(0) - exact(0)));
    dev.push_back(std::abs(dp - dp_pred));
    std::printf("  dt %.6g: dp_phi %.6f, |phi error| %.6f\n", dt, dp, ephi.back());
  }
  const auto orders = printOrders("  |dp_phi - predicted|", dts, dev);
  EXPECT_GT(std::abs(dp_pred), 0.05 * std::abs(g.p_phi(exact)) + 1e-3);  // O(1), not small
  EXPECT_NEAR(dp, dp_pred, 0.05 * std::abs(dp_pred));  // the error converges to the phantom...
  for (size_t k = 2; k < orders.size(); ++k) EXPECT_GT(orders[k], 0.8) << k;  // ... at first order
  // The attitude error does not shrink with dt (it grows towards its limit from below).
  EXPECT_GT(ephi.back(), 0.1);
  EXPECT_GT(ephi.back(), ephi.front());
}
