#pragma once
// A deterministic Saturn-like vehicle frozen at one flight time, with filter constants and gains
// that close a stable loop (checked by eigenvalues in test_closed_loop), for closed-loop tests.
#include <cmath>

#include "model/closed_loop.hpp"
#include "random_point.hpp"

namespace lvsim::test {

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

}  // namespace lvsim::test
