// The simulation layer's integrator interface: the factory by name, a user's own integrator
// registered and run through the same Observer / Solution, and failures returned (not thrown) the
// same way by every built-in integrator, through the one event core.
#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/sim/integrator.hpp"
#include "support/hybrid_fixtures.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

struct Samples : Observer {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> y;
  void sample(double ts, const Eigen::VectorXd& ys, int, bool) override { t.push_back(ts), y.push_back(ys); }
};

// A user's integrator: classical RK4 with a fixed step, no events (the interface is all it needs).
class Rk4 : public Integrator {
 public:
  explicit Rk4(double h) : h_(h) {}
  std::string name() const override { return "user-rk4"; }
  Solution solve(HybridOde& m, const Eigen::VectorXd& y0, const DriverOptions& d, Observer* obs) override {
    const int n = m.size();
    Eigen::VectorXd y = y0, k1(n), k2(n), k3(n), k4(n), yt(n);
    const long steps = std::lround((d.t_final - d.t0) / h_);
    if (obs) obs->sample(d.t0, y, m.mode(), false);
    for (long i = 0; i < steps; ++i) {
      const double t = d.t0 + static_cast<double>(i) * h_;
      m.rhs(t, y.data(), k1.data());
      yt = y + 0.5 * h_ * k1;
      m.rhs(t + 0.5 * h_, yt.data(), k2.data());
      yt = y + 0.5 * h_ * k2;
      m.rhs(t + 0.5 * h_, yt.data(), k3.data());
      yt = y + h_ * k3;
      m.rhs(t + h_, yt.data(), k4.data());
      y += h_ / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (obs) obs->sample(t + h_, y, m.mode(), false);
    }
    Solution s;
    s.stats.addSegment({{"steps", static_cast<double>(steps)}, {"rhs_evals", 4.0 * steps}});
    s.t_end = d.t_final, s.y_end = y, s.mode_end = m.mode();
    return s;
  }

 private:
  double h_;
};

std::string thrownBy(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SimIntegrator, FactoryByName) {
  IntegratorSettings s;
  s.rkg.dt = 0.01;
  EXPECT_EQ(makeIntegrator("cvode-bdf", s)->name(), "cvode-bdf");
  EXPECT_EQ(makeIntegrator("cvode-adams", s)->name(), "cvode-adams");
  EXPECT_EQ(makeIntegrator("arkode:ARKODE_VERNER_8_5_6", s)->name(), "arkode:ARKODE_VERNER_8_5_6");
  EXPECT_EQ(makeIntegrator("rkg", s)->name(), "rkg");
  EXPECT_NE(thrownBy([&] { makeIntegrator("lsoda", s); }).find("unknown integrator 'lsoda'"), std::string::npos);
  EXPECT_NE(thrownBy([&] { makeIntegrator("arkode:DOPRI", s); }).find("unknown ARKODE table 'DOPRI'"),
            std::string::npos);
  EXPECT_NE(thrownBy([&] { registerIntegrator("rkg", {}); }).find("built-in"), std::string::npos);
}

TEST(SimIntegrator, EveryIntegratorSolvesTheSameProblemTheSameWay) {
  // y_i' = -k_i y_i, closed form; each integrator within what its settings promise (tolerances
  // 1e-10 for the adaptive ones; RK4 and RKG at h = 1e-3: error ~ (k h)^4 t / 120 < 1e-11).
  registerIntegrator("user-rk4", [](const std::string&, const IntegratorSettings&) { return std::make_unique<Rk4>(1e-3); });
  IntegratorSettings s;
  s.cvode.rtol = s.arkode.rtol = 1e-10;
  s.cvode.atol = s.arkode.atol = 1e-14;
  s.cvode.max_steps = s.arkode.max_steps = 100000;
  s.rkg.dt = 1e-3;
  for (const char* name : {"cvode-bdf", "cvode-adams", "arkode:ARKODE_DORMAND_PRINCE_7_4_5",
                           "arkode:ARKODE_KVAERNO_7_4_5", "arkode:ARKODE_ARK548L2SA_8_4_5", "rkg", "user-rk4"}) {
    ExponentialDecay m({1.0, 3.0});
    const Eigen::Vector2d y0(1.0, -2.0);
    DriverOptions d;
    d.t0 = 0, d.t_final = 2, d.dt_out = 0.5;
    Samples rec;
    const Solution r = makeIntegrator(name, s)->solve(m, y0, d, &rec);
    ASSERT_EQ(r.status, RunStatus::ok) << name << ": " << r.message;
    EXPECT_EQ(rec.t.front(), 0.0) << name;
    EXPECT_EQ(rec.t.back(), 2.0) << name;
    EXPECT_LE((r.y_end - m.exact(2.0, y0)).lpNorm<Eigen::Infinity>(), 1e-9) << name;
    EXPECT_GT(r.stats.total.at("steps"), 0) << name;
  }
  EXPECT_NE(std::find(integratorNames().begin(), integratorNames().end(), "user-rk4"), integratorNames().end());
}

TEST(SimIntegrator, FailuresAreReturnedTheSameWayByEveryIntegrator) {
  // A model switching forever at one instant (ToggleForever): the one event core's guard fails
  // every integrator with "chattering" at the crossing s = 0.5 (t = 0.5), returned, not thrown.
  IntegratorSettings s;
  s.rkg.dt = 0.01;
  for (const char* name : {"cvode-bdf", "arkode:ARKODE_DORMAND_PRINCE_7_4_5", "rkg"}) {
    ToggleForever m;
    DriverOptions d;
    d.t_final = 1;
    const Solution r = makeIntegrator(name, s)->solve(m, Eigen::VectorXd::Zero(1), d, nullptr);
    ASSERT_EQ(r.status, RunStatus::failed) << name;
    ASSERT_TRUE(r.failure) << name;
    EXPECT_EQ(r.failure->flag(), "chattering") << name;
    EXPECT_NE(r.message.find("at one instant"), std::string::npos) << name << ": " << r.message;
    EXPECT_NEAR(r.failure->t(), 0.5, 0.011) << name;  // RKG sees it at the step end (held rule)
  }
  // A non-finite derivative from t = 0.3: RKG reports the state and the time, as a failure.
  FaultyDecay bad(0.3, FaultyDecay::Fault::nan);
  DriverOptions d;
  d.t_final = 1;
  const Solution r = makeIntegrator("rkg", s)->solve(bad, Eigen::VectorXd::Ones(1), d, nullptr);
  ASSERT_EQ(r.status, RunStatus::failed);
  EXPECT_EQ(r.failure->flag(), "non_finite_state");
  ASSERT_EQ(r.failure->worst().size(), 1u);
  EXPECT_EQ(r.failure->worst()[0].name, "q");
  EXPECT_NEAR(r.failure->t(), 0.3, 0.011);
}
