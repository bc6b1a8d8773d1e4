#pragma once
// A deterministic Saturn-like vehicle frozen at one flight time, with filter constants and gains
// that close a stable loop (checked by eigenvalues in test_closed_loop), for closed-loop tests.
#include <cmath>

#include "lvsim/model/closed_loop.hpp"
#include <vector>

#include "random_point.hpp"

namespace lvsim::test {

inline constexpr double kBetaMax = 5.15 * M_PI / 180.0;

// Mode shapes as in random_point.hpp (cosines over a 110 m body), sampled at fixed stations.
inline PhysicalPoint syntheticPoint(double q_dyn) {
  PhysicalPoint p;
  p.t = 60;
  p.m = 1.8e6, p.I = 6e8, p.x_cg = 35;
  p.F = 3.5e7, p.F_c = 0.8 * p.F, p.D = 5e5;
  p.q = q_dyn, p.V = 450, p.mach = 1.4, p.chi_c = 0.5;
  p.S_A = 79.46, p.C_Nalpha = 4.5, p.x_cp = 45;  // CP ahead of CG: aerodynamically unstable
  p.n_E = 4, p.m_E = 8000, p.l_E = 1.8, p.I_E = 8000 * 1.8 * 1.8 * 1.4, p.x_E = 0;
  p.zeta_E = 0.3, p.omega_E = 50;
  p.m_s << 5e4, 1e5, 4e4;
  p.x_s << 8, 26, 46;
  p.omega_s << 2.5, 3.0, 3.5;
  p.zeta_s << 0.01, 0.01, 0.01;
  p.omega_b << 12, 30, 55;
  p.zeta_b << 0.01, 0.01, 0.01;
  p.T << 4e5, 3e5, 2e5;
  p.Y_E << 1.2, -0.9, 0.7;
  p.Yp_E << -0.05, 0.08, -0.1;
  p.x_a = 70, p.x_G = 60, p.x_RG = 60;
  for (int i = 0; i < 3; ++i) {
    const double w = (i + 1.5) * M_PI / 110.0, ph = 0.1 * i;
    for (int j = 0; j < 3; ++j) {
      p.Y_s(i, j) = std::cos(w * p.x_s(j) + ph);
      p.Yp_s(i, j) = -w * std::sin(w * p.x_s(j) + ph);
      p.C_bl(i, j) = 0.05 * (i - j);
      p.C_dbl(i, j) = i == j ? 1.0 - 0.2 * i : 0.1;
    }
    p.Y_a(i) = std::cos(w * p.x_a + ph);
    p.Yp_a(i) = -w * std::sin(w * p.x_a + ph);
    p.Yp_G(i) = -w * std::sin(w * p.x_G + ph);
    p.Yp_RG(i) = p.Yp_G(i);
  }
  p.C_Nbl << 0.1, -0.1, 0.05;
  p.C_mbl << 5, -5, 3;
  p.C_Abl << 1, -0.5, 0.3;
  p.Mp_alpha = 5e7, p.Mp_beta = 3e7;
  p.Mp_eta << 1e5, -5e4, 2e4;
  makeKineticEnergyPositive(p);
  return p;
}

// One set of constants serving F_N A/B/C, F_pg, both F_rg and F_a (rad/s).
inline FilterConstants syntheticFilters() {
  FilterConstants f;
  f.zeta1 = 0.5, f.zeta2 = 0.4, f.zeta3 = 0.7, f.zeta4 = 0.7;
  f.zeta5 = 0.7, f.zeta6 = 0.4, f.zeta7 = 0.7, f.zeta8 = 0.7;
  f.omega1 = 20, f.omega2 = 30, f.omega3 = 25, f.omega4 = 40, f.omega5 = 50;
  f.omega6 = 30, f.omega7 = 25, f.omega8 = 40, f.omega9 = 50;
  f.omega_r1 = 10, f.omega_r2 = 30, f.omega_a = 3;
  return f;
}

// Constant gains a0, a1, g2, g3, g4 (and a2 for the integral) from t = 0: TGC1 = TGC2 = 0 selects
// the a_o2 and g_21 pieces for all t.
inline GainScheduleParams constantGains(double a0, double a1, double g2, double g3, double g4, double a2 = 0) {
  GainScheduleParams g;
  g.a_o = g.a_o2 = a0, g.a_1 = a1, g.g_21 = g2, g.g_3 = g3, g.g_4 = g4, g.a_2 = a2;
  g.TGC1 = g.TGC2 = 0;
  return g;
}

inline CoefficientTable constantTable(const Section2& c) { return CoefficientTable({c.t}, {c}); }


// Test loops on the synthetic point: option, notch, integral, E8 form, q, constant wind.
struct Case {
  ControlOption option = ControlOption::One;
  NotchOption notch = NotchOption::A;
  bool integral = false, printed = false;
  double q = 2.0e4, alpha_w = 0.02;
  AccelMethod accel = AccelMethod::LU;
};

inline Section2 synthetic(double q) { return computeSection2(syntheticPoint(q), Variant::Resolved); }

inline ClosedLoopVehicle makeVehicle(const Case& k, StopConfig stop = {}, AeroConfig aero = {}) {
  CoefficientTable table = constantTable(synthetic(k.q));
  if (k.accel == AccelMethod::CascadeTables) table.computeCascadeTables();
  ControlConfig ctl;
  ctl.option = k.option;
  ctl.notch = k.notch;
  ctl.filters = syntheticFilters();
  ctl.gains = GainSchedule(constantGains(0.9, 0.69, 0.002, 0.0, 5e-4, k.integral ? 0.2 : 0.0));
  ctl.use_integral = k.integral;
  ctl.option2_printed_form = k.printed;
  ClosedLoopOptions opt;
  opt.accel = k.accel;
  return ClosedLoopVehicle(table, ctl, stop, aero, Table1D({0.0}, {k.alpha_w}), opt);
}

// Classical RK4 (independent of the integrators under test).
inline Eigen::VectorXd rhs(ClosedLoopVehicle& v, double t, const Eigen::VectorXd& y) {
  Eigen::VectorXd d(v.size());
  v.rhs(t, y.data(), d.data());
  return d;
}

inline Eigen::VectorXd rk4Step(ClosedLoopVehicle& v, double t, const Eigen::VectorXd& y, double h) {
  const Eigen::VectorXd k1 = rhs(v, t, y), k2 = rhs(v, t + h / 2, y + h / 2 * k1);
  const Eigen::VectorXd k3 = rhs(v, t + h / 2, y + h / 2 * k2), k4 = rhs(v, t + h, y + h * k3);
  return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// An event-located RK4 (bisection of the crossing inside the step) of a loop driven hard into
// the stop: a 0.15 rad attitude error at high q asks for 0.9*0.15 rad > beta_max.
struct HybridRun {
  std::vector<EventRecord> events;
  double max_abs_beta = 0;
  bool stuck_exact = true;
};

inline HybridRun runHybrid(ClosedLoopVehicle& v, Eigen::VectorXd y, double t_end, double h) {
  HybridRun run;
  double t = 0;
  const auto crossed = [](double g0, double g1, int dir) { return dir > 0 ? g0 < 0 && g1 >= 0 : g0 > 0 && g1 <= 0; };
  while (t < t_end - 1e-12) {
    Eigen::VectorXd y1 = rk4Step(v, t, y, h);
    const int nw = v.numWitnesses();
    std::vector<double> g0(nw), g1(nw);
    v.witnesses(t, y.data(), g0.data());
    v.witnesses(t + h, y1.data(), g1.data());
    int hit = -1;
    for (int i = 0; i < nw && hit < 0; ++i)
      if (crossed(g0[i], g1[i], v.witnessDirection(i))) hit = i;
    if (hit < 0) {
      t += h, y = y1;
    } else {
      double lo = 0, hi = 1;
      std::vector<double> gm(nw);
      while ((hi - lo) * h > 1e-13) {
        const double mid = (lo + hi) / 2;
        const Eigen::VectorXd ym = rk4Step(v, t, y, mid * h);
        v.witnesses(t + mid * h, ym.data(), gm.data());
        (crossed(g0[hit], gm[hit], v.witnessDirection(hit)) ? hi : lo) = mid;
      }
      y = rk4Step(v, t, y, hi * h), t += hi * h;
      EventRecord ev;
      if (v.handleWitness(t, y, hit, v.witnessDirection(hit), ev)) run.events.push_back(ev);
      for (int n = 0; n < 4 && v.checkModeExit(t, y, ev); ++n) run.events.push_back(ev);
    }
    run.max_abs_beta = std::max(run.max_abs_beta, std::abs(y(kBeta)));
    if (v.gimbalMode() != GimbalMode::Free)
      run.stuck_exact &= y(kBeta) == stopSide(v.gimbalMode()) * kBetaMax && y(kDof + kBeta) == 0.0;
  }
  return run;
}


}  // namespace lvsim::test
