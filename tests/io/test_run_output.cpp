// The run recorder and the run file (RUNFILE.md, docs/hdf5-schema.md "Run-file schema"): a tiny
// hybrid model fed to a RunRecorder by hand, written with writeRunH5 and read back with H5Reader.
// The writer stores doubles verbatim, so values are compared exactly (tolerance 0) unless noted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"
#include "lvsim/io/run_output.hpp"

namespace fs = std::filesystem;
using namespace lvsim;

namespace {

constexpr double kW = 3.0, kZeta = 0.05, kA = 20.0;  // rad/s, 1, 1/s
constexpr double kBetaMax = 0.09;                     // rad
constexpr double kAmp = 0.12;                         // rad

// A gimbal on a spring with one stop: mode 0 free, beta'' = -w^2 beta - 2 zeta w beta'; mode 1 held
// on the positive stop, beta' = beta'' = 0. A first-order filter F_a.x1' = -a x + beta follows it.
class FakeStop : public HybridOde {
 public:
  int size() const override { return 3; }
  void rhs(double, const double* y, double* yd) override {
    yd[0] = mode_ == 0 ? y[1] : 0.0;
    yd[1] = mode_ == 0 ? -kW * kW * y[0] - 2 * kZeta * kW * y[1] : 0.0;
    yd[2] = -kA * y[2] + y[0];
  }
  std::vector<std::string> stateNames() const override { return {"beta", "beta_dot", "F_a.x1"}; }
  int mode() const override { return mode_; }
  void setMode(int m) override { mode_ = m; }

  // Outputs: beta, beta_dot (states first, the filter state left out), alpha = beta / 2, q_alpha
  // with q = 1000 t Pa, BM_x = 1e5 N m/rad beta, and gimbal_mode.
  Eigen::VectorXd outputs(double t, const Eigen::VectorXd& y) const {
    Eigen::VectorXd o(6);
    o << y(0), y(1), 0.5 * y(0), 500.0 * t * y(0), 1e5 * y(0), static_cast<double>(mode_);
    return o;
  }
  Eigen::MatrixXd jacobian(int m) const {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 3);
    if (m == 0) J(0, 1) = 1, J(1, 0) = -kW * kW, J(1, 1) = -2 * kZeta * kW;
    J(2, 0) = 1, J(2, 2) = -kA;
    return J;
  }

 private:
  int mode_ = 0;
};

RunNames fakeNames() {
  return {{"beta", "beta_dot", "F_a.x1"}, {"rad", "rad/s", "m/s"}, {"beta", "beta_dot", "alpha", "q_alpha", "BM_x", "gimbal_mode"},
          {"rad", "rad/s", "rad", "Pa rad", "N m", "1"}};
}

// What the CLI does: set the mode, evaluate, restore.
RunEvalFn evalOf(FakeStop& m) {
  return [&m](double t, const Eigen::VectorXd& y, int mode, Eigen::VectorXd& ydot, Eigen::VectorXd& out) {
    const int saved = m.mode();
    m.setMode(mode);
    m.rhs(t, y.data(), ydot.data());
    out = m.outputs(t, y);
    m.setMode(saved);
  };
}

RunEigenFn eigenOf(const FakeStop& m) {
  return [&m](double, const Eigen::VectorXd&, int mode) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(m.jacobian(mode), false).eigenvalues().eval();
  };
}

Eigen::VectorXd freeState(double t) { return Eigen::Vector3d(kAmp * std::sin(kW * t), kAmp * kW * std::cos(kW * t), 0.01 * t); }

const double kHit = std::asin(kBetaMax / kAmp) / kW;  // the free motion reaches the stop here

// Samples every 0.1 s on [0, 1], the stop contact at kHit (before/after samples), and steps.
void feed(RunRecorder& rec, double t_end = 1.0) {
  EventRecord ev;
  ev.t = kHit, ev.kind = "stick_pos", ev.witness = 0, ev.direction = 1, ev.mode_before = 0, ev.mode_after = 1;
  ev.y_before = freeState(kHit);
  ev.y_after = ev.y_before;
  ev.y_after(0) = kBetaMax, ev.y_after(1) = 0.0;
  ev.detail = 2.5;
  bool hit = false;
  long rhs = 0;
  for (int k = 0; 0.1 * k <= t_end + 1e-12; ++k) {
    const double t = 0.1 * k;
    if (!hit && t > kHit) {
      rec.sample(kHit, ev.y_before, 0, true);
      rec.event(ev);
      rec.sample(kHit, ev.y_after, 1, true);
      hit = true;
    }
    Eigen::VectorXd y = hit ? ev.y_after : freeState(t);
    y(2) = 0.01 * t;
    rec.sample(t, y, hit ? 1 : 0, false);
    if (k > 0) {
      rhs += 5;
      rec.step({t, 0.1, 2, hit ? 1 : 0, hit ? 1 : 0, k, rhs, 0, 1, k / 4, 0});
    }
  }
}

SolverStats twoSegments() {
  SolverStats s;
  s.addSegment({{"steps", 3}, {"rhs_evals", 15}, {"last_step", 0.1}, {"wall_time_s", 0.01}});
  s.addSegment({{"steps", 7}, {"rhs_evals", 35}, {"last_step", 0.05}, {"root_evals", 3}});
  return s;
}

RunStatusInfo okStatus() {
  RunStatusInfo s;
  s.integrator = "cvode-bdf", s.variant = "resolved", s.impact_law = "seed", s.stop_rule = "event";
  return s;
}

const std::map<std::string, std::string> kConfig = {{"solver.kind", "cvode"}, {"stop.beta_max", "0.09"}};
const ProvenanceAttrs kProv = {{"title", "lvsim run-file test"}, {"lvsim_version", "0.0-test"}};

std::vector<double> values(const Eigen::Map<const Eigen::VectorXd>& c) { return {c.data(), c.data() + c.size()}; }

class RunFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "lvsim_run_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  fs::path dir;
  FakeStop model;
};

}  // namespace

TEST(RunOutputUnits, PerSecond) {
  EXPECT_EQ(perSecond("rad"), "rad/s");
  EXPECT_EQ(perSecond("rad/s"), "rad/s^2");
  EXPECT_EQ(perSecond("m/s^2"), "m/s^3");
  EXPECT_EQ(perSecond("rad s"), "rad");
  EXPECT_EQ(perSecond("rad s^2"), "rad s");
  EXPECT_EQ(perSecond("rad s^3"), "rad s^2");
  EXPECT_EQ(perSecond("1"), "1/s");
  EXPECT_EQ(perSecond("s"), "1");
  EXPECT_EQ(perSecond("Pa rad"), "Pa rad/s");
}

TEST(RunOutputUnits, StiffnessRatio) {
  Eigen::VectorXcd l(4);
  l << std::complex<double>(-0.5, 3.0), std::complex<double>(-0.5, -3.0), -40.0, 0.0;
  EXPECT_EQ(stiffnessRatio(l), 80.0);  // 40 / 0.5, both exact in binary
  EXPECT_EQ(stiffnessRatio(Eigen::VectorXcd::Zero(3)), 0.0);
}

TEST_F(RunFile, RecorderRejectsBadInput) {
  RunNames bad = fakeNames();
  bad.state_units.pop_back();
  EXPECT_THROW(RunRecorder(bad, evalOf(model)), std::invalid_argument);
  EXPECT_THROW(RunRecorder(fakeNames(), {}), std::invalid_argument);
  EXPECT_THROW(RunRecorder(fakeNames(), evalOf(model), {}, 0.5), std::invalid_argument);
  EXPECT_THROW(RunRecorder(fakeNames(), evalOf(model), eigenOf(model), -1.0), std::invalid_argument);
  RunRecorder rec(fakeNames(), evalOf(model));
  rec.sample(1.0, freeState(1.0), 0, false);
  EXPECT_THROW(rec.sample(0.5, freeState(0.5), 0, false), std::invalid_argument);
  EXPECT_THROW(rec.sample(2.0, Eigen::VectorXd::Zero(2), 0, false), std::invalid_argument);
}

// The recorder stores the model's own rhs and outputs in the sample's mode, and leaves the model's
// mode as it was.
TEST_F(RunFile, RecorderEvaluatesInTheSampleMode) {
  RunRecorder rec(fakeNames(), evalOf(model));
  feed(rec);
  const RunRecord& r = rec.record();
  ASSERT_EQ(r.t.size(), 13u);  // 11 grid samples + 2 event samples
  EXPECT_EQ(model.mode(), 0);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    model.setMode(r.mode[k]);
    const Eigen::VectorXd y = r.y.row(k);
    Eigen::VectorXd yd(3);
    model.rhs(r.t[k], y.data(), yd.data());
    EXPECT_EQ(r.ydot.row(k), yd) << k;
    EXPECT_EQ(r.outputs.row(k), model.outputs(r.t[k], y)) << k;
  }
  model.setMode(0);
  EXPECT_EQ(r.steps.size(), 10u);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.is_event[3], 1);  // kHit = asin(0.75) / 3 = 0.2827 s lies between the samples 0.2 and 0.3
  EXPECT_EQ(r.is_event[4], 1);
  EXPECT_EQ(r.t[3], kHit);
}

TEST_F(RunFile, WritesEveryGroupOfTheSchema) {
  RunRecorder rec(fakeNames(), evalOf(model));
  feed(rec);
  const RunRecord& rr = rec.record();
  const std::string path = file("run.h5");
  writeRunH5(path, rr, twoSegments(), okStatus(), kConfig, kProv);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 1);  // no temporary file left
  H5Reader r(path);
  EXPECT_EQ(r.groups(), (std::vector<std::string>{"config", "events", "solver", "steps", "trajectory"}));

  // Root.
  EXPECT_EQ(r.stringAttr("/", "title"), "lvsim run-file test");
  EXPECT_EQ(r.stringAttr("/", "lvsim_version"), "0.0-test");
  EXPECT_EQ(r.stringAttr("/", "integrator"), "cvode-bdf");
  EXPECT_EQ(r.stringAttr("/", "status"), "ok");
  EXPECT_EQ(r.stringAttr("/", "status_message"), "");
  EXPECT_EQ(r.stringAttr("/", "failure_flag"), "");
  EXPECT_TRUE(std::isnan(r.doubleAttr("/", "failure_time")));
  EXPECT_EQ(r.stringAttr("/", "failure_worst"), "");
  EXPECT_EQ(r.stringAttr("/", "variant"), "resolved");
  EXPECT_EQ(r.stringAttr("/", "impact_law"), "seed");
  EXPECT_EQ(r.stringAttr("/", "stop_rule"), "event");

  // Trajectory: outputs, the state not among them, ddt_ of every state, mode, flags.
  EXPECT_EQ(r.datasets("trajectory"),
            (std::vector<std::string>{"BM_x", "F_a.x1", "alpha", "beta", "beta_dot", "ddt_F_a.x1", "ddt_beta",
                                      "ddt_beta_dot", "gimbal_flag", "gimbal_mode", "is_event_sample", "mode",
                                      "q_alpha", "time"}));
  EXPECT_EQ(r.readSeries("trajectory/time"), rr.t);
  const RunNames n = fakeNames();
  for (int j = 0; j < 6; ++j) {
    const std::string p = "trajectory/" + n.output_names[j];
    EXPECT_EQ(r.readSeries(p), values(rr.outputs.column(j))) << p;
    EXPECT_EQ(r.stringAttr(p, "units"), n.output_units[j]) << p;
    EXPECT_EQ(r.scaleName(p, 0), "time");
  }
  EXPECT_EQ(r.readSeries("trajectory/F_a.x1"), values(rr.y.column(2)));
  EXPECT_EQ(r.stringAttr("trajectory/F_a.x1", "units"), "m/s");
  EXPECT_EQ(r.stringAttr("trajectory/F_a.x1", "long_name"), "F_a filter state x1");
  EXPECT_EQ(r.stringAttr("trajectory/beta", "long_name"), "engine gimbal angle");
  EXPECT_EQ(r.stringAttr("trajectory/beta_dot", "long_name"), "rate of engine gimbal angle");
  const char* ddt_units[] = {"rad/s", "rad/s^2", "m/s^2"};
  for (int i = 0; i < 3; ++i) {
    const std::string p = "trajectory/ddt_" + n.state_names[i];
    EXPECT_EQ(r.readSeries(p), values(rr.ydot.column(i))) << p;
    EXPECT_EQ(r.stringAttr(p, "units"), ddt_units[i]) << p;
  }
  // The event samples: before (free) ddt_beta = beta_dot, after (on the stop) 0.
  EXPECT_EQ(r.readSeries("trajectory/ddt_beta")[4], 0.0);
  EXPECT_EQ(r.readSeries("trajectory/ddt_beta")[3], values(rr.y.column(1))[3]);
  EXPECT_EQ(r.readIntSeries("trajectory/mode"), (std::vector<std::int64_t>{0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(r.readIntSeries("trajectory/gimbal_flag"), r.readIntSeries("trajectory/mode"));
  EXPECT_EQ(r.intArrayAttr("trajectory/gimbal_flag", "flag_values"), (std::vector<std::int64_t>{0, 1, -1}));
  EXPECT_EQ(r.stringAttr("trajectory/gimbal_flag", "flag_meanings"), "free stuck_pos stuck_neg");
  EXPECT_EQ(r.readIntSeries("trajectory/is_event_sample"),
            (std::vector<std::int64_t>{0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0}));

  // Steps.
  EXPECT_EQ(r.datasets("steps"), (std::vector<std::string>{"err_test_fails", "h", "jac_evals", "mode", "nonlin_conv_fails",
                                                           "order", "rhs_evals", "rhs_evals_ls", "segment", "step",
                                                           "steps", "t"}));
  EXPECT_EQ(r.readIntSeries("steps/step"), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(r.readIntSeries("steps/rhs_evals").back(), 50);
  EXPECT_EQ(r.readIntSeries("steps/err_test_fails").back(), 2);  // 10 / 4
  EXPECT_EQ(r.readIntSeries("steps/segment")[2], 1);             // the third step ends after kHit
  EXPECT_EQ(r.readSeries("steps/t")[9], 0.1 * 10);
  EXPECT_EQ(r.scaleName("steps/h", 0), "step");

  // Events.
  EXPECT_EQ(r.readSeries("events/t"), std::vector<double>{kHit});
  EXPECT_EQ(r.readIntSeries("events/kind"), std::vector<std::int64_t>{0});
  EXPECT_EQ(r.intArrayAttr("events/kind", "flag_values"), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(r.stringAttr("events/kind", "flag_meanings"), "stick_pos stick_neg graze release aero_switch breakpoint");
  EXPECT_EQ(r.readIntSeries("events/witness"), std::vector<std::int64_t>{0});
  EXPECT_EQ(r.readIntSeries("events/direction"), std::vector<std::int64_t>{1});
  EXPECT_EQ(r.readIntSeries("events/mode_before"), std::vector<std::int64_t>{0});
  EXPECT_EQ(r.readIntSeries("events/mode_after"), std::vector<std::int64_t>{1});
  EXPECT_EQ(r.readSeries("events/detail"), std::vector<double>{2.5});
  const H5Matrix yb = r.read2D("events/y_before"), ya = r.read2D("events/y_after");
  EXPECT_EQ(yb.rows, 1u);
  EXPECT_EQ(yb.cols, 3u);
  EXPECT_EQ(yb.data, (std::vector<double>(rr.events[0].y_before.data(), rr.events[0].y_before.data() + 3)));
  EXPECT_EQ(ya.data, (std::vector<double>{kBetaMax, 0.0, rr.events[0].y_after(2)}));
  EXPECT_EQ(r.scaleName("events/y_after", 0), "event");
  EXPECT_EQ(r.scaleName("events/y_after", 1), "state");
  EXPECT_EQ(r.stringAttr("events/state", "names"), "beta beta_dot F_a.x1");
  EXPECT_EQ(r.stringAttr("events/state", "units_list"), "rad, rad/s, m/s");

  // Solver: totals (counters summed, last_step the last segment's) and one series per key.
  EXPECT_EQ(r.doubleAttr("solver", "steps"), 10.0);
  EXPECT_EQ(r.doubleAttr("solver", "rhs_evals"), 50.0);
  EXPECT_EQ(r.doubleAttr("solver", "last_step"), 0.05);
  EXPECT_EQ(r.doubleAttr("solver", "root_evals"), 3.0);
  EXPECT_EQ(r.intAttr("solver", "n_segments"), 2);
  EXPECT_EQ(r.intAttr("solver", "n_events"), 1);
  EXPECT_EQ(r.readIntSeries("solver/segment"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(r.readSeries("solver/steps"), (std::vector<double>{3, 7}));
  const auto roots = r.readSeries("solver/root_evals");
  EXPECT_TRUE(std::isnan(roots[0]));  // not reported by the first segment
  EXPECT_EQ(roots[1], 3.0);
  EXPECT_EQ(r.stringAttr("solver/last_step", "units"), "s");
  EXPECT_EQ(r.stringAttr("solver/wall_time_s", "units"), "s");
  EXPECT_EQ(r.stringAttr("solver/rhs_evals", "units"), "1");

  // Config.
  EXPECT_EQ(r.stringAttr("config", "solver.kind"), "cvode");
  EXPECT_EQ(r.stringAttr("config", "stop.beta_max"), "0.09");
  EXPECT_FALSE(r.exists("diagnostics"));
}

// Eigenvalues at the first sample at or after t0 + k eigen_dt, with the stiffness ratio.
TEST_F(RunFile, EigenDiagnostics) {
  RunRecorder rec(fakeNames(), evalOf(model), eigenOf(model), 0.25);
  feed(rec);
  const std::string path = file("eig.h5");
  writeRunH5(path, rec.record(), twoSegments(), okStatus(), kConfig, kProv);
  H5Reader r(path);
  // Multiples 0, 0.25, 0.5, 0.75, 1.0 -> samples 0, kHit (0.2827, the event's before-sample), 0.5,
  // 0.8, 1.0. 0.1 * 10 rounds to 1.0 exactly.
  EXPECT_EQ(r.readSeries("diagnostics/time_diag"), (std::vector<double>{0.0, kHit, 0.1 * 5, 0.1 * 8, 0.1 * 10}));
  EXPECT_EQ(r.doubleAttr("diagnostics", "eigen_dt"), 0.25);
  const H5Matrix re = r.read2D("diagnostics/eig_re"), im = r.read2D("diagnostics/eig_im");
  ASSERT_EQ(re.rows, 5u);
  ASSERT_EQ(re.cols, 3u);
  EXPECT_EQ(r.scaleName("diagnostics/eig_re", 1), "eig_index");
  // Free mode: -a and -zeta w +- i w sqrt(1 - zeta^2). Eigen's QR iteration gives them to a few ulp
  // of max|lambda| = a = 20, so 1e-12 absolute is ample.
  const double wd = kW * std::sqrt(1 - kZeta * kZeta);
  std::vector<double> sorted_re(re.data.begin(), re.data.begin() + 3), abs_im;
  std::sort(sorted_re.begin(), sorted_re.end());
  for (int j = 0; j < 3; ++j) abs_im.push_back(std::abs(im.data[j]));
  std::sort(abs_im.begin(), abs_im.end());
  EXPECT_NEAR(sorted_re[0], -kA, 1e-12);
  EXPECT_NEAR(sorted_re[1], -kZeta * kW, 1e-12);
  EXPECT_NEAR(sorted_re[2], -kZeta * kW, 1e-12);
  EXPECT_NEAR(abs_im[0], 0.0, 1e-12);
  EXPECT_NEAR(abs_im[1], wd, 1e-12);
  EXPECT_NEAR(abs_im[2], wd, 1e-12);
  const auto ratio = r.readSeries("diagnostics/stiffness_ratio");
  // a / (zeta w) = 133.3; the Re parts carry ~1e-15 absolute error, relative 1e-13 on 0.15.
  EXPECT_NEAR(ratio[0], kA / (kZeta * kW), 1e-10 * kA / (kZeta * kW));
  // ratio[1] is the free mode too; rows 2..4 are on the stop (mode 1), where only -a decays: ratio 1
  // (the zero eigenvalues are excluded).
  EXPECT_NEAR(ratio[1], kA / (kZeta * kW), 1e-10 * kA / (kZeta * kW));
  EXPECT_NEAR(ratio[2], 1.0, 1e-14);
  EXPECT_NEAR(ratio[4], 1.0, 1e-14);
}

// The times of an integrator's grid, t0 + k dt computed with rounding, still hit every multiple once.
TEST_F(RunFile, EigenScheduleToleratesRounding) {
  RunRecorder rec(fakeNames(), evalOf(model), eigenOf(model), 0.1);
  const double t0 = 0.7;
  for (int k = 0; k <= 30; ++k) rec.sample(t0 + k * (0.1 / 3.0), freeState(0), 0, false);
  const auto& e = rec.record().eigen;
  ASSERT_EQ(e.size(), 11u);  // t0, t0 + 0.1, ..., t0 + 1.0: every third sample
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_EQ(e[i].t, t0 + static_cast<double>(3 * i) * (0.1 / 3.0)) << i;
}

TEST_F(RunFile, FailedRunKeepsWhatWasComputed) {
  RunRecorder rec(fakeNames(), evalOf(model));
  feed(rec, 0.5);
  RunStatusInfo s = okStatus();
  s.ok = false, s.integrator = "rkg";
  s.message = "CV_CONV_FAILURE at t = 0.5: beta";
  s.failure_flag = "CV_CONV_FAILURE", s.failure_time = 0.5;
  s.worst = {{"beta", 3.5}, {"beta_dot", 1.25}};
  const std::string path = file("failed.h5");
  SolverStats one;
  one.addSegment({{"steps", 5}});
  writeRunH5(path, rec.record(), one, s, kConfig, kProv);
  H5Reader r(path);
  EXPECT_EQ(r.stringAttr("/", "status"), "failed");
  EXPECT_EQ(r.stringAttr("/", "integrator"), "rkg");
  EXPECT_EQ(r.stringAttr("/", "status_message"), s.message);
  EXPECT_EQ(r.stringAttr("/", "failure_flag"), "CV_CONV_FAILURE");
  EXPECT_EQ(r.doubleAttr("/", "failure_time"), 0.5);
  EXPECT_EQ(r.stringAttr("/", "failure_worst"), "beta 3.5\nbeta_dot 1.25");
  EXPECT_EQ(r.readSeries("trajectory/time").size(), 8u);  // 0 .. 0.5 and the two event samples
  EXPECT_EQ(r.readSeries("trajectory/time").back(), 0.5);
  EXPECT_EQ(r.readSeries("events/t").size(), 1u);
}

// No events, no steps, no segments: the groups are still there with zero-length scales.
TEST_F(RunFile, EmptyGroups) {
  RunRecorder rec(fakeNames(), evalOf(model), eigenOf(model), 1.0);
  const std::string path = file("empty.h5");
  writeRunH5(path, rec.record(), SolverStats{}, okStatus(), {}, {});
  H5Reader r(path);
  EXPECT_TRUE(r.readSeries("trajectory/time").empty());
  EXPECT_TRUE(r.readSeries("events/t").empty());
  EXPECT_EQ(r.read2D("events/y_before").cols, 3u);
  EXPECT_TRUE(r.readIntSeries("steps/step").empty());
  EXPECT_TRUE(r.readIntSeries("solver/segment").empty());
  EXPECT_EQ(r.intAttr("solver", "n_segments"), 0);
  EXPECT_EQ(r.read2D("diagnostics/eig_re").rows, 0u);
}

TEST_F(RunFile, InconsistentInputLeavesNoFile) {
  RunRecorder rec(fakeNames(), evalOf(model));
  feed(rec);
  RunRecord bad = rec.record();
  bad.events[0].kind = "bounce";
  const std::string path = file("bad.h5");
  EXPECT_THROW(writeRunH5(path, bad, twoSegments(), okStatus(), kConfig, kProv), OutputError);
  RunStatusInfo s = okStatus();
  s.integrator = "euler";
  EXPECT_THROW(writeRunH5(path, rec.record(), twoSegments(), s, kConfig, kProv), OutputError);
  s = okStatus();
  s.ok = false;  // no message
  EXPECT_THROW(writeRunH5(path, rec.record(), twoSegments(), s, kConfig, kProv), OutputError);
  bad = rec.record();
  bad.outputs = SampleColumns(2);  // outputs of the wrong width, as many as the samples
  for (std::size_t k = 0; k < bad.t.size(); ++k) bad.outputs.push_back(Eigen::Vector2d(1, 2));
  EXPECT_THROW(writeRunH5(path, bad, twoSegments(), okStatus(), kConfig, kProv), OutputError);
  bad = rec.record();
  bad.mode.pop_back();  // one mode fewer than samples
  EXPECT_THROW(writeRunH5(path, bad, twoSegments(), okStatus(), kConfig, kProv), OutputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 0);
}

// Sample run files for tests/cli/check_run_python.sh: $LVSIM_RUN_SAMPLE (every group, diagnostics) and
// $LVSIM_RUN_SAMPLE_EMPTY (no samples, events, steps or segments); temporary files when unset.
TEST(RunSample, WritesSampleFiles) {
  const char* env_full = std::getenv("LVSIM_RUN_SAMPLE");
  const char* env_empty = std::getenv("LVSIM_RUN_SAMPLE_EMPTY");
  const std::string tmp = (fs::temp_directory_path() / ("lvsim_run_sample." + std::to_string(::getpid()))).string();
  const std::string full = env_full ? env_full : tmp + ".h5", empty = env_empty ? env_empty : tmp + ".empty.h5";
  FakeStop model;
  RunRecorder rec(fakeNames(), evalOf(model), eigenOf(model), 0.25);
  feed(rec);
  writeRunH5(full, rec.record(), twoSegments(), okStatus(), kConfig, kProv);
  RunRecorder none(fakeNames(), evalOf(model), eigenOf(model), 0.25);
  writeRunH5(empty, none.record(), SolverStats{}, okStatus(), kConfig, kProv);
  EXPECT_EQ(H5Reader(full).readSeries("trajectory/time").size(), 13u);
  EXPECT_TRUE(H5Reader(empty).readSeries("trajectory/time").empty());
  if (!env_full) fs::remove(full);
  if (!env_empty) fs::remove(empty);
}
