// ARKODE (ARKStep with the time-dependent mass matrix M(t) of the closed-loop vehicle) against
// closed forms and against CVODE: the mass-matrix form itself, observed orders of the ERK tables,
// stop-event times against the RK4 bisection reference, and the reference flight against CVODE
// Adams at tight tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "lvsim/io/run_case.hpp"
#include "lvsim/sim/simulate.hpp"
#include "lvsim/solvers/arkode_integrator.hpp"
#include "support/closed_loop_vehicle.hpp"
#include "support/hybrid_fixtures.hpp"

using namespace lvsim;
using namespace lvsim::test;

namespace {

struct Samples : Observer {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> y;
  std::vector<int> mode;
  void sample(double ts, const Eigen::VectorXd& ys, int m, bool) override {
    t.push_back(ts), y.push_back(ys), mode.push_back(m);
  }
};

ArkodeOptions tightArkode(const std::string& table) {
  ArkodeOptions o;
  o.table = table;
  o.rtol = 1e-12;
  o.atol = 1e-16;
  o.max_steps = 1000000;
  return o;
}

}  // namespace

TEST(Arkode, TableCatalogue) {
  // ARKODE's built-ins: explicit orders 2-8, DIRK 2-5, the five ARK ImEx pairs.
  std::set<int> erk_orders;
  int imex = 0;
  for (const ArkodeTable& t : arkodeTables()) {
    if (t.kind == ArkodeTableKind::erk) erk_orders.insert(t.order);
    imex += t.kind == ArkodeTableKind::imex;
  }
  EXPECT_EQ(erk_orders, (std::set<int>{2, 3, 4, 5, 6, 8}));  // 6.4.1 has no order-7 ERK
  EXPECT_EQ(imex, 5);
  const ArkodeTable* dp = findArkodeTable("ARKODE_DORMAND_PRINCE_7_4_5");
  ASSERT_NE(dp, nullptr);
  EXPECT_EQ(dp->order, 5);
  EXPECT_EQ(dp->embedded_order, 4);
  EXPECT_EQ(findArkodeTable("ARKODE_KNOTH_WOLKE_3_3")->embedded_order, 0);
  EXPECT_EQ(findArkodeTable("ARKODE_ARK548L2SA_8_4_5")->kind, ArkodeTableKind::imex);
  EXPECT_EQ(findArkodeTable("DORMAND_PRINCE"), nullptr);
}

TEST(Arkode, MassMatrixFormReproducesTheRhs) {
  // M(t) rhs(t, y) = F(t, y) in exact arithmetic (rhs solves M_9 q'' = f by LU): in floating point
  // the difference is rounding, a few ulps of the largest term times cond(M_9) (~10 here), so
  // 1e-11 of |F| + |M rhs| has margin. Every control option, the printed Option 2 form (q'' in the
  // actuator input), the integral state, both stuck modes.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-2, 1e-2);
  for (const Case& k : {Case{}, Case{ControlOption::One, NotchOption::B, true}, Case{ControlOption::Two},
                        Case{ControlOption::Two, NotchOption::A, false, true}}) {
    ClosedLoopVehicle v = makeVehicle(k);
    ASSERT_NE(v.massMatrixForm(), nullptr);
    for (int mode : {0, 1, -1}) {
      v.setMode(mode);
      Eigen::VectorXd y(v.size()), ydot(v.size()), F(v.size());
      for (int i = 0; i < v.size(); ++i) y(i) = u(rng);
      Eigen::MatrixXd M;
      v.massMatrix(0.5, M);
      v.rhs(0.5, y.data(), ydot.data());
      v.forcing(0.5, y.data(), F.data());
      const Eigen::VectorXd MF = M * ydot;
      const double scale = F.cwiseAbs().maxCoeff() + MF.cwiseAbs().maxCoeff();
      EXPECT_LE((MF - F).cwiseAbs().maxCoeff(), 1e-11 * scale) << "mode " << mode << " option " << int(k.option);
      EXPECT_FALSE(M.isIdentity()) << "the mass matrix must carry M_9";
    }
  }
}

TEST(Arkode, ErkObservedOrders) {
  // Fixed steps h = 2^-1 ... 2^-9 on x'' = -x over t = 64 (steps land on t exactly): global error
  // C h^p. Orders from the two finest halvings whose errors lie above rounding and in the
  // asymptotic range: fine error > 3e-13 (30x the rounding floor of ~1e-14 that the converged
  // levels show: <= 0.05 in the order), coarse error < 1e-3.
  for (const char* name : {"ARKODE_HEUN_EULER_2_1_2", "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ZONNEVELD_5_3_4",
                           "ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_VERNER_8_5_6", "ARKODE_FEHLBERG_13_7_8"}) {
    const ArkodeTable& tab = *findArkodeTable(name);
    std::vector<double> err;
    for (int level = 1; level <= 9; ++level) {
      HarmonicOscillator m(1.0);
      Eigen::VectorXd y0(2);
      y0 << 1.0, 0.5;
      ArkodeOptions o;
      o.table = name;
      o.fixed_step = std::ldexp(1.0, -level);
      o.max_steps = 100000;
      DriverOptions d;
      d.t0 = 0, d.t_final = 64;
      const HybridResult r = runHybridArkode(m, y0, o, d);
      ASSERT_EQ(r.status, RunStatus::ok) << r.message;
      err.push_back((r.y_end - m.exact(64.0, y0)).lpNorm<Eigen::Infinity>());
    }
    std::vector<double> orders;
    for (std::size_t n = 1; n < err.size(); ++n)
      if (err[n] > 3e-13 && err[n - 1] < 1e-3) orders.push_back(std::log2(err[n - 1] / err[n]));
    ASSERT_GE(orders.size(), 2u) << name;
    for (std::size_t k = orders.size() - 2; k < orders.size(); ++k) {
      std::printf("%-32s observed order %.3f (nominal %d)\n", name, orders[k], tab.order);
      EXPECT_NEAR(orders[k], tab.order, 0.2) << name;
    }
  }
}

TEST(Arkode, StopEventTimesMatchTheBisectionReference) {
  // As RunCvode.StopContactAndReleaseMatchAnIndependentReference: driven into the stop; the RK4
  // reference at h = 1e-4 s with bisection to 1e-13 s errs below 1e-10 s in the event times.
  Case k;
  k.q = 3.5e4, k.alpha_w = 0.05;
  ClosedLoopVehicle ref = makeVehicle(k);
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(ref.size());
  y0(kPhi) = 0.15;
  const HybridRun expected = runHybrid(ref, y0, 2.0, 1e-4);
  ASSERT_GE(expected.events.size(), 2u);
  for (const char* table : {"ARKODE_DORMAND_PRINCE_7_4_5", "ARKODE_ESDIRK547L2SA2_7_4_5"}) {
    ClosedLoopVehicle v = makeVehicle(k);
    DriverOptions d;
    d.t0 = 0, d.t_final = 2.0, d.dt_out = 1e-3;
    Samples rec;
    const HybridResult r = runHybridArkode(v, y0, tightArkode(table), d, &rec);
    ASSERT_EQ(r.status, RunStatus::ok) << r.message;
    // At the located release beta''_free is zero to rounding, so the first step's beta motion
    // has the sign of rounding: DP5 may graze the stop at the release instant. That contact resets
    // beta to the stop and beta' (~1e-12) to 0, a no-op at this accuracy; it is checked, then
    // left out of the comparison with the reference's physical events.
    std::vector<EventRecord> events;
    for (const EventRecord& e : r.events) {
      if (e.kind == "breakpoint") continue;
      if (e.kind == "graze" && !events.empty() && events.back().kind == "release" && e.t == events.back().t) {
        EXPECT_LE((e.y_after - e.y_before).cwiseAbs().maxCoeff(), 1e-10) << table;
        continue;
      }
      events.push_back(e);
    }
    ASSERT_EQ(events.size(), expected.events.size()) << table;
    for (std::size_t n = 0; n < events.size(); ++n) {
      EXPECT_EQ(events[n].kind, expected.events[n].kind);
      EXPECT_NEAR(events[n].t, expected.events[n].t, 1e-9) << table << " " << events[n].kind;
      EXPECT_FALSE(events[n].witness_name.empty());
    }
    for (std::size_t n = 0; n < rec.t.size(); ++n)
      if (rec.mode[n] != 0) {  // held: the Lagrange interpolant of a constant, to a few ulps
        EXPECT_NEAR(std::abs(rec.y[n](kBeta)), kBetaMax, 1e-15) << table << " t " << rec.t[n];
      }
  }
}

namespace {

// The reference flight (configs/saturn_v_as506_case.toml) over 70-75 s, near max q with the wind
// acting (the Data Program takes ~5 s: built once for the program). The span is short because the
// four tight runs take ~3.5 s per flight second here (60-80 s measured 72 s; the full flight would
// take ~10 min, out of the suite's budget); 60-80 s gave 3.7e-9 (DP5) and 4.0e-9 (ESDIRK5) of peak.
class ReferenceFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    c_ = new RunCase(readRunCase(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506_case.toml"));
    c_->t0 = kT0, c_->t_final = kT1;
    c_->driver.dt_out = 0.05;
    p_ = new Problem(buildCaseProblem(*c_));
  }
  static void TearDownTestSuite() {
    delete p_;
    delete c_;
  }
  static Samples run(Integrator& integ) {
    Samples rec;
    p_->model->setMode(0);
    const Solution s = integ.solve(*p_->model, p_->y0, driverOf(*c_, *p_), &rec);
    EXPECT_EQ(s.status, RunStatus::ok) << integ.name() << ": " << s.message;
    return rec;
  }
  static constexpr double kT0 = 70.0, kT1 = 75.0;
  static RunCase* c_;
  static Problem* p_;
};
RunCase* ReferenceFlight::c_ = nullptr;
Problem* ReferenceFlight::p_ = nullptr;

}  // namespace

TEST_F(ReferenceFlight, ArkodeMatchesCvodeAdams) {
  // First pass (rtol 1e-8) for each state's peak; then every integrator at rtol 1e-12 with
  // atol_i = 1e-12 peak_i (bending rates are ~0.05 m/s, filter states smaller still). The global
  // errors are ~1e-10 of peak, so the integrators agree to 1e-8 of peak on every state.
  IntegratorSettings first = settingsOf(*c_);
  first.cvode.rtol = 1e-8;
  const Samples pass = run(*makeIntegrator("cvode-adams", first));
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(p_->model->size());
  for (const auto& y : pass.y) peak = peak.cwiseMax(y.cwiseAbs());
  const double floor = 1e-6 * peak.maxCoeff();
  IntegratorSettings tight = settingsOf(*c_);
  std::vector<double> atol;
  for (int i = 0; i < peak.size(); ++i) atol.push_back(1e-12 * std::max(peak(i), floor));
  tight.cvode.rtol = tight.arkode.rtol = 1e-12;
  tight.cvode.atol_vec = tight.arkode.atol_vec = atol;
  tight.cvode.max_steps = tight.arkode.max_steps = 1000000;
  const Samples ref = run(*makeIntegrator("cvode-adams", tight));
  const auto names = p_->model->stateNames();
  for (const char* name : {"arkode:ARKODE_DORMAND_PRINCE_7_4_5", "arkode:ARKODE_ESDIRK547L2SA2_7_4_5"}) {
    const Samples a = run(*makeIntegrator(name, tight));
    ASSERT_EQ(a.t.size(), ref.t.size()) << name;
    Eigen::VectorXd worst = Eigen::VectorXd::Zero(peak.size());
    for (std::size_t n = 0; n < a.t.size(); ++n) {
      ASSERT_EQ(a.t[n], ref.t[n]);
      worst = worst.cwiseMax((a.y[n] - ref.y[n]).cwiseAbs());
    }
    Eigen::Index i;
    const double rel = (worst.array() / peak.array().max(floor)).maxCoeff(&i);
    std::printf("%s: largest difference %.3e of peak (%s)\n", name, rel, names[i].c_str());
    for (int k = 0; k < peak.size(); ++k) EXPECT_LE(worst(k), 1e-8 * std::max(peak(k), floor)) << name << " " << names[k];
  }
}
