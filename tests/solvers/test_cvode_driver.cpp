#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "lvsim/solvers/hybrid_driver.hpp"
#include "support/hybrid_fixtures.hpp"

using namespace lvsim;
using lvsim::test::BouncingBall;
using lvsim::test::ExponentialDecay;
using lvsim::test::FaultyDecay;
using lvsim::test::GimbalStop;
using lvsim::test::HarmonicOscillator;
using lvsim::test::ToggleForever;

namespace {

struct Recorder : Observer {
  struct Sample {
    double t;
    Eigen::VectorXd y;
    int mode;
    bool is_event;
  };
  std::vector<Sample> samples;
  std::vector<StepInfo> steps;
  std::vector<EventRecord> events;
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event) override {
    samples.push_back({t, y, mode, is_event});
  }
  void step(const StepInfo& s) override { steps.push_back(s); }
  void event(const EventRecord& e) override { events.push_back(e); }
};

std::vector<EventRecord> stateEvents(const HybridResult& r) {
  std::vector<EventRecord> out;
  for (const auto& e : r.events) {
    if (e.kind != "breakpoint") out.push_back(e);
  }
  return out;
}

// Counters add over segments; the last-value keys are checked in SolverStats' own test.
void expectTotalsAreSegmentSums(const SolverStats& s) {
  for (const char* k : {"steps", "rhs_evals", "rhs_evals_ls", "jac_evals", "lin_setups",
                        "err_test_fails", "nonlin_iters", "nonlin_conv_fails", "root_evals"}) {
    double sum = 0;
    for (const auto& seg : s.segments) sum += seg.at(k);
    EXPECT_EQ(s.total.at(k), sum) << k;
  }
}

// ---------------------------------------------------------------- smooth problems, all solvers

struct SolverCase {
  CvodeMethod method;
  LinearSolverKind ls;
  JacobianKind jac;
};

std::string caseName(const testing::TestParamInfo<SolverCase>& i) {
  return std::string(i.param.method == CvodeMethod::bdf ? "Bdf" : "Adams") +
         (i.param.ls == LinearSolverKind::dense ? "Dense" : "Klu") +
         (i.param.jac == JacobianKind::analytic ? "Analytic" : "Dq");
}

class SmoothProblems : public testing::TestWithParam<SolverCase> {
 protected:
  CvodeOptions options() const {
    CvodeOptions o;
    o.method = GetParam().method;
    o.linear_solver = GetParam().ls;
    o.jacobian = GetParam().jac;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.max_steps = 5000;
    return o;
  }
  // The counters are what the model saw: every f call is either nfe or nfeLS, every Jacobian
  // call a jac_eval; a DQ Jacobian costs f calls, an analytic one none.
  void expectStatsMatchModel(const HybridResult& r, const test::CountedOde& m) const {
    const StatMap& s = r.stats.total;
    ASSERT_EQ(r.stats.segments.size(), 1u);
    EXPECT_GT(s.at("steps"), 0);
    EXPECT_EQ(static_cast<double>(m.n_rhs), s.at("rhs_evals") + s.at("rhs_evals_ls"));
    if (GetParam().jac == JacobianKind::dq) {
      EXPECT_GT(s.at("rhs_evals_ls"), 0);
      EXPECT_EQ(m.n_jac, 0);
    } else {
      EXPECT_EQ(s.at("rhs_evals_ls"), 0);
      EXPECT_EQ(static_cast<double>(m.n_jac), s.at("jac_evals"));
    }
    EXPECT_GT(s.at("jac_evals"), 0);  // Newton iteration for Adams too
    EXPECT_GE(s.at("last_order"), 1);
    EXPECT_GT(s.at("wall_time_s"), 0);
  }
};

// rtol 1e-10, atol 1e-12: the global error is at most the sum of the local errors, ~1e-10 per
// step. The decay contracts them (observed ~1e-10). The undamped oscillator does not: its error
// grows linearly, about 6e-9 per period for BDF (~320 steps/period), so it is checked over one.
// The two closed-form problems, run with options o: the result, the samples and the largest error
// of any sample (the oscillator's v scaled by 1 / omega, so both components are O(1)).
struct ClosedFormRun {
  HybridResult r;
  Recorder rec;
  double err = 0;
};

ClosedFormRun decayRun(ExponentialDecay& m, const CvodeOptions& o) {
  Eigen::VectorXd y0(3);
  y0 << 1, 2, -1;
  DriverOptions d;
  d.t_final = 2;
  d.dt_out = 0.05;
  ClosedFormRun c;
  c.r = runHybridCvode(m, y0, o, d, &c.rec);
  for (const auto& s : c.rec.samples) c.err = std::max(c.err, (s.y - m.exact(s.t, y0)).cwiseAbs().maxCoeff());
  return c;
}

// The decay run of every nonlinear solver: it succeeds, samples the 41 grid points and stays within
// 1e-8 of the closed form (the bound above).
void expectDecayMatchesClosedForm(const ClosedFormRun& c) {
  ASSERT_EQ(c.r.status, RunStatus::ok) << c.r.message;
  ASSERT_EQ(c.rec.samples.size(), 41u);
  EXPECT_LT(c.err, 1e-8);
}

ClosedFormRun oscillatorRun(HarmonicOscillator& m, const CvodeOptions& o, bool sample_steps) {
  Eigen::VectorXd y0(2);
  y0 << 1, 0.5;
  DriverOptions d;
  d.t_final = 1;
  d.dt_out = 0.01;
  d.sample_steps = sample_steps;
  ClosedFormRun c;
  c.r = runHybridCvode(m, y0, o, d, &c.rec);
  for (const auto& s : c.rec.samples)
    c.err = std::max(c.err, (s.y - m.exact(s.t, y0)).cwiseAbs().maxCoeff() / (2 * M_PI));
  return c;
}

TEST_P(SmoothProblems, ExponentialDecayMatchesClosedForm) {
  ExponentialDecay m({1.0, 10.0, 0.1});
  const ClosedFormRun c = decayRun(m, options());
  ASSERT_NO_FATAL_FAILURE(expectDecayMatchesClosedForm(c));
  EXPECT_EQ(c.rec.samples.back().t, 2.0);
  expectStatsMatchModel(c.r, m);
}

TEST_P(SmoothProblems, HarmonicOscillatorMatchesClosedForm) {
  HarmonicOscillator m(2 * M_PI);
  const ClosedFormRun c = oscillatorRun(m, options(), true);
  ASSERT_EQ(c.r.status, RunStatus::ok) << c.r.message;
  EXPECT_LT(c.err, 1e-8);  // x and v / omega are both O(1)
  expectStatsMatchModel(c.r, m);
  EXPECT_EQ(static_cast<double>(c.rec.steps.size()), c.r.stats.total.at("steps"));
  EXPECT_GT(c.rec.samples.size(), 101u);  // grid + internal steps
}

INSTANTIATE_TEST_SUITE_P(
    AllSolvers, SmoothProblems,
    testing::Values(SolverCase{CvodeMethod::bdf, LinearSolverKind::dense, JacobianKind::analytic},
                    SolverCase{CvodeMethod::bdf, LinearSolverKind::dense, JacobianKind::dq},
                    SolverCase{CvodeMethod::bdf, LinearSolverKind::klu, JacobianKind::analytic},
                    SolverCase{CvodeMethod::adams, LinearSolverKind::dense, JacobianKind::analytic},
                    SolverCase{CvodeMethod::adams, LinearSolverKind::dense, JacobianKind::dq},
                    SolverCase{CvodeMethod::adams, LinearSolverKind::klu, JacobianKind::analytic}),
    caseName);

TEST(CvodeOptions, RejectsInconsistentChoices) {
  HarmonicOscillator m(1);
  FaultyDecay no_jac(1, FaultyDecay::Fault::nan);
  auto expectBad = [](HybridOde& model, CvodeOptions o) {
    EXPECT_THROW(validateOptions(o, model), std::invalid_argument);
  };
  CvodeOptions o;
  o.linear_solver = LinearSolverKind::klu;
  o.jacobian = JacobianKind::dq;
  expectBad(m, o);
  o = {};
  o.method = CvodeMethod::adams;
  o.stald = true;
  expectBad(m, o);
  o = {};
  o.atol_vec = {1e-8};
  expectBad(m, o);
  o = {};
  o.rtol = 0;
  expectBad(m, o);
  o = {};
  o.jacobian = JacobianKind::analytic;
  expectBad(no_jac, o);
  o = {};
  o.method = CvodeMethod::bdf;
  o.max_order = 6;
  expectBad(m, o);
  DriverOptions d;
  d.t_final = 0;
  EXPECT_THROW(runHybridCvode(m, Eigen::VectorXd::Zero(2), CvodeOptions{}, d), std::invalid_argument);
  d.t_final = 1;
  EXPECT_THROW(runHybridCvode(m, Eigen::VectorXd::Zero(3), CvodeOptions{}, d), std::invalid_argument);
}

// ---------------------------------------------------------------- fixed-point iteration

// Functional iteration needs no Jacobian and no linear solver: the model's Jacobian is never
// called, CVODE counts no Jacobian and no linear-solver RHS, and every RHS call is an nfe. Same
// accuracy argument as SmoothProblems (rtol 1e-10: the local errors sum to ~1e-10 per unit time);
// the iteration converges because h k < 1 at the steps the accuracy asks for (k <= 10 here). Plain
// (m = 0) and Anderson-accelerated (m = 2) iteration, Adams and BDF.
struct FixedPointCase {
  CvodeMethod method;
  int m;
};

class FixedPoint : public testing::TestWithParam<FixedPointCase> {
 protected:
  CvodeOptions options() const {
    CvodeOptions o;
    o.method = GetParam().method;
    o.nonlinear_solver = NonlinearSolverKind::fixed_point;
    o.fixed_point_m = GetParam().m;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.max_steps = 5000;
    return o;
  }
  static void expectNoNewtonWork(const HybridResult& r, const test::CountedOde& m) {
    const StatMap& s = r.stats.total;
    EXPECT_EQ(m.n_jac, 0);
    EXPECT_EQ(s.at("jac_evals"), 0);
    EXPECT_EQ(s.at("rhs_evals_ls"), 0);
    EXPECT_EQ(s.at("lin_setups"), 0);
    EXPECT_EQ(static_cast<double>(m.n_rhs), s.at("rhs_evals"));
    EXPECT_GE(s.at("nonlin_iters"), s.at("steps"));  // at least one iteration per step
  }
};

TEST_P(FixedPoint, ExponentialDecayMatchesClosedForm) {
  ExponentialDecay m({1.0, 10.0, 0.1});
  const ClosedFormRun c = decayRun(m, options());
  ASSERT_NO_FATAL_FAILURE(expectDecayMatchesClosedForm(c));
  expectNoNewtonWork(c.r, m);
}

TEST_P(FixedPoint, HarmonicOscillatorMatchesClosedForm) {
  HarmonicOscillator m(2 * M_PI);
  const ClosedFormRun c = oscillatorRun(m, options(), false);
  ASSERT_EQ(c.r.status, RunStatus::ok) << c.r.message;
  EXPECT_LT(c.err, 1e-8);
  expectNoNewtonWork(c.r, m);
}

INSTANTIATE_TEST_SUITE_P(Solvers, FixedPoint,
                         testing::Values(FixedPointCase{CvodeMethod::adams, 0}, FixedPointCase{CvodeMethod::adams, 2},
                                         FixedPointCase{CvodeMethod::bdf, 0}),
                         [](const testing::TestParamInfo<FixedPointCase>& i) {
                           return std::string(i.param.method == CvodeMethod::bdf ? "Bdf" : "Adams") + "M" +
                                  std::to_string(i.param.m);
                         });

// Where the problem is stiff at the step the run must take, the iteration diverges: decay rate
// k = 1e4 with hmin = 1e-2 gives h k = 100, far outside the iteration's contraction (h k l_0 < 1),
// so the first step fails to converge at hmin and the run fails with CVODE's flag at t0. Without
// hmin CVODE cuts the step below 1/k and the same iteration converges: the failure is the forced
// step's, and it is reported, not hidden.
TEST(FixedPointFailure, DivergenceOnAStiffProblemIsAConvergenceFailure) {
  ExponentialDecay m({1e4});
  DriverOptions d;
  d.t_final = 1;
  d.dt_out = 0.1;
  CvodeOptions o;
  o.method = CvodeMethod::bdf;
  o.hmin = 1e-2;
  o.nonlinear_solver = NonlinearSolverKind::fixed_point;
  const HybridResult r = runHybridCvode(m, Eigen::VectorXd::Ones(1), o, d);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "CV_CONV_FAILURE") << r.message;
  EXPECT_EQ(r.failure->t(), 0.0);
  ASSERT_EQ(r.failure->worst().size(), 1u);
  EXPECT_EQ(r.failure->worst()[0].name, "y0");
  o.hmin = 0;
  d.t_final = 1e-2;  // 100 / k: the steps stay below 1/k
  d.dt_out = 0;
  o.max_steps = 100000;
  EXPECT_EQ(runHybridCvode(m, Eigen::VectorXd::Ones(1), o, d).status, RunStatus::ok);
}

TEST(CvodeOptions, FixedPointRefusesNewtonOptions) {
  HarmonicOscillator m(1);
  CvodeOptions o;
  o.nonlinear_solver = NonlinearSolverKind::fixed_point;
  EXPECT_NO_THROW(validateOptions(o, m));
  o.jacobian = JacobianKind::analytic;
  EXPECT_THROW(validateOptions(o, m), std::invalid_argument);
  o.jacobian = JacobianKind::dq;
  o.linear_solver = LinearSolverKind::klu;
  EXPECT_THROW(validateOptions(o, m), std::invalid_argument);
  o.linear_solver = LinearSolverKind::dense;
  o.fixed_point_m = 3;  // deeper than the 2 states
  EXPECT_THROW(validateOptions(o, m), std::invalid_argument);
  o.fixed_point_m = 2;
  EXPECT_NO_THROW(validateOptions(o, m));
  o.nonlinear_solver = NonlinearSolverKind::newton;  // m without the fixed point
  EXPECT_THROW(validateOptions(o, m), std::invalid_argument);
}

TEST(CvodeOptions, PerComponentAtolAndStaldRun) {
  ExponentialDecay m({1.0, 2.0});
  Eigen::VectorXd y0(2);
  y0 << 1, 1;
  CvodeOptions o;
  o.atol_vec = {1e-12, 1e-13};
  o.rtol = 1e-10;
  o.stald = true;
  o.jacobian = JacobianKind::analytic;
  DriverOptions d;
  const HybridResult r = runHybridCvode(m, y0, o, d);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_LT((r.y_end - m.exact(1.0, y0)).cwiseAbs().maxCoeff(), 1e-8);
}

// ---------------------------------------------------------------- the gimbal stop

CvodeOptions tightOptions(BreakpointPolicy p) {
  CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.jacobian = JacobianKind::analytic;
  o.max_steps = 100000;
  o.breakpoints = p;
  return o;
}

class GimbalReversal : public testing::TestWithParam<BreakpointPolicy> {};

// Push beyond the stop (U0 = 0.15 rad > x_max = 0.0899 rad), stick, reverse the command at T,
// release, swing over and stick on the other side.
TEST_P(GimbalReversal, ContactTimesReleaseAndHoldMatchPhysics) {
  GimbalStop::Params p;
  GimbalStop m(p);
  DriverOptions d;
  d.t_final = 2;
  d.dt_out = 1e-3;
  d.sample_steps = true;
  Recorder rec;
  const HybridResult r = runHybridCvode(m, Eigen::Vector2d::Zero(), tightOptions(GetParam()), d, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;

  const auto ev = stateEvents(r);
  ASSERT_EQ(ev.size(), 3u);  // stick, release, stick: no chattering, no spurious re-detection
  EXPECT_EQ(ev[0].kind, "stick_pos");
  EXPECT_EQ(ev[1].kind, "release");
  EXPECT_EQ(ev[2].kind, "stick_neg");

  // Independent oracle: bisection of the analytic free response. Root-location error is the
  // state error (~rtol * x_max ~ 1e-13) over the contact speed (~1.7 rad/s) plus CVODE's root
  // tolerance 100 U (t + h) ~ 1e-13 s: 1e-9 s has a wide margin yet catches any step-sized error.
  const double t_c1 = test::firstCrossing(
      [&](double tau) { return test::freeResponse(p.zeta, p.omega, p.U0, 0, 0, tau); }, p.x_max, p.T);
  EXPECT_NEAR(ev[0].t, t_c1, 1e-9);
  // Step reversal: the free acceleration at the stop changes sign at T exactly. With a breakpoint
  // policy the release is the mode-exit check at T; with "ignore" it is the witness root at the
  // jump, located to CVODE's root tolerance.
  EXPECT_NEAR(ev[1].t, p.T, 1e-9);
  if (GetParam() != BreakpointPolicy::ignore) {
    EXPECT_EQ(ev[1].t, p.T);
  }
  EXPECT_LT(m.aFree(ev[1].t, p.x_max, 0), 0);
  const double t_c2 = ev[1].t + test::firstCrossing(
      [&](double tau) { return test::freeResponse(p.zeta, p.omega, -p.U0, p.x_max, 0, tau); },
      -p.x_max, 1.0);
  EXPECT_NEAR(ev[2].t, t_c2, 1e-9);
  EXPECT_GT(ev[0].detail, 0);  // pushing into the stop: a stick, not a graze
  EXPECT_EQ(ev[0].y_after(0), p.x_max);
  EXPECT_EQ(ev[0].y_after(1), 0.0);

  // The stop holds in every sample: the only overshoot is the pre-event sample at the root,
  // ~ contact speed * root tolerance ~ 1e-13.
  int n_event_samples = 0;
  for (const auto& s : rec.samples) {
    EXPECT_LE(std::abs(s.y(0)), p.x_max + 1e-12) << "t = " << s.t;
    if (s.mode != GimbalStop::free) {
      EXPECT_EQ(s.y(0), (s.mode == GimbalStop::stuck_pos ? 1 : -1) * p.x_max) << "t = " << s.t;
      EXPECT_EQ(s.y(1), 0.0) << "t = " << s.t;
    }
    n_event_samples += s.is_event;
  }
  EXPECT_EQ(n_event_samples, 6);  // before and after each of the three instants
  EXPECT_EQ(rec.samples.back().t, 2.0);
  EXPECT_EQ(r.mode_end, GimbalStop::stuck_neg);

  // One segment per restart; the totals are the segments' sums and match what the model saw.
  EXPECT_EQ(r.stats.segments.size(), 4u);
  expectTotalsAreSegmentSums(r.stats);
  EXPECT_EQ(static_cast<double>(m.n_rhs), r.stats.total.at("rhs_evals") + r.stats.total.at("rhs_evals_ls"));
  EXPECT_EQ(static_cast<double>(m.n_jac), r.stats.total.at("jac_evals"));
  EXPECT_EQ(static_cast<double>(m.n_witness), r.stats.total.at("root_evals"));
  EXPECT_EQ(static_cast<double>(rec.steps.size()), r.stats.total.at("steps"));
  EXPECT_EQ(rec.steps.back().steps, static_cast<long>(r.stats.total.at("steps")));
  EXPECT_EQ(rec.steps.back().segment, 3);
  EXPECT_EQ(r.stats.segments[1].at("t_start"), ev[0].t);
  EXPECT_EQ(r.stats.segments[1].at("t_end"), ev[1].t);
}

INSTANTIATE_TEST_SUITE_P(Policies, GimbalReversal,
                         testing::Values(BreakpointPolicy::ignore, BreakpointPolicy::stop,
                                         BreakpointPolicy::reinit),
                         [](const auto& i) { return std::string(toString(i.param)); });

// Ramp reversal: s a_free = w^2 (u(t) - x_max) crosses zero smoothly at T + (U0 - x_max)/r, a
// witness root (not a breakpoint) whose exact location is that closed form.
TEST(GimbalStop, RampReleaseAtClosedFormTime) {
  GimbalStop::Params p;
  p.ramp_rate = 0.5;
  GimbalStop m(p);
  DriverOptions d;
  d.t_final = 1.5;
  d.dt_out = 1e-2;
  const HybridResult r = runHybridCvode(m, Eigen::Vector2d::Zero(), tightOptions(BreakpointPolicy::reinit), d);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  const auto ev = stateEvents(r);
  ASSERT_GE(ev.size(), 2u);
  EXPECT_EQ(ev[1].kind, "release");
  EXPECT_EQ(ev[1].witness, 0);
  EXPECT_EQ(ev[1].direction, -1);
  EXPECT_NEAR(ev[1].t, p.T + (p.U0 - p.x_max) / p.ramp_rate, 1e-9);
}

// Command inside the stop (0.06 rad) but a 15 % overshoot carries x to the stop: the free
// acceleration there points back inside, so the contact is a graze: x' := 0, stay free, and the
// damped motion never returns to the stop.
TEST(GimbalStop, GrazeStaysFree) {
  GimbalStop::Params p;
  p.U0 = 0.06;
  p.zeta = 0.05;
  p.T = 10;
  GimbalStop m(p);
  DriverOptions d;
  d.t_final = 3;
  d.dt_out = 1e-3;
  Recorder rec;
  const HybridResult r = runHybridCvode(m, Eigen::Vector2d::Zero(), tightOptions(BreakpointPolicy::reinit), d, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, "graze");
  EXPECT_LT(r.events[0].detail, 0);
  const double t_c = test::firstCrossing(
      [&](double tau) { return test::freeResponse(p.zeta, p.omega, p.U0, 0, 0, tau); }, p.x_max, 1.0);
  EXPECT_NEAR(r.events[0].t, t_c, 1e-9);
  for (const auto& s : rec.samples) {
    EXPECT_EQ(s.mode, GimbalStop::free);
    EXPECT_LE(s.y(0), p.x_max + 1e-12);
  }
}

// ---------------------------------------------------------------- chattering guards

// Restitution 0.8 from 1 m: the bounces accumulate at t_Z = t1 (1 + e)/(1 - e), t1 = sqrt(2/g).
// Without a guard the driver would restart ever closer to t_Z (and, once the bounces sink below
// the tolerances, lose the ball through the floor); it must stop just before t_Z. Bounce k + 1
// lasts 0.8 times bounce k, so the window holds 21 bounces about 40 bounces before accuracy is lost.
TEST(ChatteringGuard, ZenoBallStopsWithChatteringFailure) {
  BouncingBall m(0.8);
  Eigen::Vector2d y0(1.0, 0.0);
  DriverOptions d;
  d.t_final = 5;
  CvodeOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const auto t0 = std::chrono::steady_clock::now();
  const HybridResult r = runHybridCvode(m, y0, o, d);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  ASSERT_EQ(r.status, RunStatus::failed);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->flag(), "chattering");
  EXPECT_NE(r.message.find("21 state events within 0.001 s"), std::string::npos) << r.message;
  const double t_z = std::sqrt(2 / 9.81) * 1.8 / 0.2;
  EXPECT_LT(r.failure->t(), t_z);
  EXPECT_GT(r.failure->t(), t_z - d.chatter_window);
  EXPECT_GT(r.events.size(), 20u);
  EXPECT_FALSE(r.stats.segments.empty());
}

TEST(ChatteringGuard, EndlessModeSwitchingAtOneInstantIsCaught) {
  ToggleForever m;
  DriverOptions d;
  d.t_final = 1;
  const HybridResult r = runHybridCvode(m, Eigen::VectorXd::Zero(1), CvodeOptions{}, d);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "chattering");
  EXPECT_NE(r.message.find("at one instant"), std::string::npos) << r.message;
  EXPECT_NEAR(r.failure->t(), 0.5, 1e-6);
}

// ---------------------------------------------------------------- statistics vs raw CVODE

extern "C" int rawRhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double k[3] = {1.0, 10.0, 0.1};
  for (int i = 0; i < 3; ++i) NV_Ith_S(ydot, i) = -k[i] * NV_Ith_S(y, i);
  return 0;
}
extern "C" int rawJac(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void*, N_Vector, N_Vector, N_Vector) {
  const double k[3] = {1.0, 10.0, 0.1};
  for (int i = 0; i < 3; ++i) SM_ELEMENT_D(J, i, i) = -k[i];
  return 0;
}

// One segment, same problem and options: the driver's map equals CVODE's own getters exactly
// (the call sequences are identical, so the counters are deterministic).
TEST(SolverStats, SingleSegmentEqualsRawCvodeGetters) {
  ExponentialDecay m({1.0, 10.0, 0.1});
  Eigen::VectorXd y0(3);
  y0 << 1, 2, -1;
  CvodeOptions o;
  o.jacobian = JacobianKind::analytic;
  DriverOptions d;
  d.t_final = 2;
  d.dt_out = 0.1;
  const HybridResult r = runHybridCvode(m, y0, o, d);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.stats.segments.size(), 1u);
  const StatMap& s = r.stats.segments[0];

  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(3, ctx);
  for (int i = 0; i < 3; ++i) NV_Ith_S(y, i) = y0(i);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rawRhs, 0.0, y);
  CVodeSStolerances(mem, o.rtol, o.atol);
  SUNMatrix A = SUNDenseMatrix(3, 3, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetJacFn(mem, rawJac);
  CVodeSetStopTime(mem, 2.0);
  sunrealtype t = 0;
  while (CVode(mem, 2.0, y, &t, CV_ONE_STEP) == CV_SUCCESS) {
  }
  EXPECT_EQ(t, 2.0);
  long v;
  CVodeGetNumSteps(mem, &v);
  EXPECT_EQ(s.at("steps"), v);
  CVodeGetNumRhsEvals(mem, &v);
  EXPECT_EQ(s.at("rhs_evals"), v);
  CVodeGetNumJacEvals(mem, &v);
  EXPECT_EQ(s.at("jac_evals"), v);
  CVodeGetNumLinSolvSetups(mem, &v);
  EXPECT_EQ(s.at("lin_setups"), v);
  CVodeGetNumErrTestFails(mem, &v);
  EXPECT_EQ(s.at("err_test_fails"), v);
  CVodeGetNumNonlinSolvIters(mem, &v);
  EXPECT_EQ(s.at("nonlin_iters"), v);
  CVodeGetNumNonlinSolvConvFails(mem, &v);
  EXPECT_EQ(s.at("nonlin_conv_fails"), v);
  int q;
  CVodeGetLastOrder(mem, &q);
  EXPECT_EQ(s.at("last_order"), q);
  sunrealtype h;
  CVodeGetLastStep(mem, &h);
  EXPECT_EQ(s.at("last_step"), h);
  CVodeGetActualInitStep(mem, &h);
  EXPECT_EQ(s.at("initial_step"), h);
  EXPECT_EQ(s.at("t_start"), 0.0);
  EXPECT_EQ(s.at("t_end"), 2.0);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

// ---------------------------------------------------------------- failures keep partial results

TEST(SolverFailure, MaxStepsReportsFlagTimeAndWorstComponents) {
  HarmonicOscillator m(2 * M_PI);
  CvodeOptions o;
  o.max_steps = 10;
  DriverOptions d;
  d.t_final = 10;
  Recorder rec;
  const HybridResult r = runHybridCvode(m, Eigen::Vector2d(1, 0), o, d, &rec);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "CV_TOO_MUCH_WORK");
  EXPECT_GT(r.failure->t(), 0);
  EXPECT_LT(r.failure->t(), 10);
  ASSERT_EQ(r.failure->worst().size(), 2u);
  EXPECT_GE(r.failure->worst()[0].value, r.failure->worst()[1].value);
  EXPECT_NE(r.message.find("CV_TOO_MUCH_WORK"), std::string::npos);
  EXPECT_NE(r.message.find("largest weighted local errors: " + r.failure->worst()[0].name + "="),
            std::string::npos) << r.message;
  // Partial results: the t0 sample, the steps taken, one closed segment.
  ASSERT_EQ(rec.samples.size(), 1u);
  ASSERT_EQ(r.stats.segments.size(), 1u);
  EXPECT_EQ(r.stats.total.at("steps"), 11);
  EXPECT_EQ(rec.steps.size(), 11u);  // the observer saw the step that broke the limit
  EXPECT_EQ(r.t_end, r.failure->t());
}

// A NaN derivative is recoverable: CVODE cuts the step until t_n + h == t_n just below the first
// bad time (0.5 - 2^-54), then crawls with zero-length steps until max_steps stops it. So the
// failure pins the blow-up time to one ulp and says why.
TEST(SolverFailure, NanFromSomeTimeOnFailsAtThatTime) {
  FaultyDecay m(0.5, FaultyDecay::Fault::nan);
  DriverOptions d;
  d.t_final = 1;
  d.dt_out = 0.1;
  Recorder rec;
  CvodeOptions o;
  o.rtol = 1e-10;
  o.max_steps = 200;
  const HybridResult r = runHybridCvode(m, Eigen::VectorXd::Ones(1), o, d, &rec);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "CV_TOO_MUCH_WORK") << r.message;
  EXPECT_NE(r.failure->detail().find("non-finite derivatives at t = 0.5"), std::string::npos)
      << r.message;
  EXPECT_LT(r.failure->t(), 0.5);
  EXPECT_GE(r.failure->t(), std::nextafter(0.5, 0.0));
  ASSERT_EQ(r.failure->worst().size(), 1u);
  EXPECT_EQ(r.failure->worst()[0].name, "q");
  ASSERT_EQ(rec.samples.size(), 5u);  // t = 0 ... 0.4 kept and correct (rtol 1e-10, O(1) decay)
  for (const auto& s : rec.samples) EXPECT_NEAR(s.y(0), std::exp(-s.t), 1e-8);
}

TEST(SolverFailure, ModelExceptionIsFatalWithItsMessage) {
  FaultyDecay m(0.5, FaultyDecay::Fault::exception);
  DriverOptions d;
  const HybridResult r = runHybridCvode(m, Eigen::VectorXd::Ones(1), CvodeOptions{}, d);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "CV_RHSFUNC_FAIL");
  EXPECT_NE(r.failure->detail().find("table lookup out of range"), std::string::npos) << r.message;
  EXPECT_LE(r.failure->t(), 0.5);
}

// ---------------------------------------------------------------- breakpoints

// The decay rate jumps from 1 to 3 at t_b = 0.37 (off the 0.1 grid).
class Breakpoints : public testing::TestWithParam<BreakpointPolicy> {};

TEST_P(Breakpoints, LandExactlyAndCountSegments) {
  const double t_b = 0.37;
  ExponentialDecay m({1.0}, {3.0}, t_b);
  CvodeOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.breakpoints = GetParam();
  DriverOptions d;
  d.dt_out = 0.1;
  Recorder rec;
  const HybridResult r = runHybridCvode(m, Eigen::VectorXd::Ones(1), o, d, &rec);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  bool at_tb = false;
  double err = 0;
  for (const auto& s : rec.samples) {
    at_tb |= s.t == t_b;
    err = std::max(err, std::abs(s.y(0) - m.exact(s.t, Eigen::VectorXd::Ones(1))(0)));
  }
  const bool ignore = GetParam() == BreakpointPolicy::ignore;
  EXPECT_EQ(at_tb, !ignore);
  EXPECT_EQ(r.events.size(), ignore ? 0u : 1u);
  EXPECT_EQ(rec.samples.size(), ignore ? 11u : 12u);
  EXPECT_EQ(r.stats.segments.size(), GetParam() == BreakpointPolicy::reinit ? 2u : 1u);
  if (GetParam() == BreakpointPolicy::reinit) {
    EXPECT_EQ(r.stats.segments[0].at("t_end"), t_b);
    EXPECT_EQ(r.stats.segments[1].at("t_start"), t_b);
    expectTotalsAreSegmentSums(r.stats);
  }
  // Stopping at the kink keeps the tolerance-level accuracy (same bound as the smooth tests).
  if (!ignore) {
    EXPECT_LT(err, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Policies, Breakpoints,
                         testing::Values(BreakpointPolicy::ignore, BreakpointPolicy::stop,
                                         BreakpointPolicy::reinit),
                         [](const auto& i) { return std::string(toString(i.param)); });

}  // namespace
