#include "lvsim/model/coefficients.hpp"

namespace lvsim {

namespace {
// q S_A/(T V): the aero damping factor; q vanishes like V^2, so the term goes to 0 with V.
double aeroRateFactor(double qS, double V) { return V > 0 ? qS / V : 0.0; }
}  // namespace

Section2 computeSection2(const PhysicalPoint& p, Variant variant) {
  Section2 c;
  c.t = p.t;
  const double qS = p.q * p.S_A, n = p.n_E, mEl = p.m_E * p.l_E, lever = p.x_cg - p.x_E;

  c.U_t = (p.F - p.D) / p.m;
  c.A_t = qS * p.C_Nalpha / p.m;
  c.B_t = p.F_c / p.m;
  c.B_E = n * mEl / p.m;
  c.G_tl = (p.F / p.m) * p.Yp_E + (qS / p.m) * p.C_Nbl;
  c.Nbar_tl = p.m_s / p.m;

  c.A_r = qS * p.C_Nalpha * (p.x_cg - p.x_cp) / p.I;
  c.B_r = p.F_c * lever / p.I;
  c.C_E = -n * (p.I_E + mEl * lever) / p.I;
  for (int j = 0; j < kTanks; ++j) c.Nbar_rl(j) = (p.x_cg - p.x_s(j)) * p.m_s(j) / p.I;
  c.N_rl = c.U_t * p.m_s / p.I;
  c.G_rl = -p.F * (p.Y_E + lever * p.Yp_E) / p.I + (qS / p.I) * p.C_mbl;

  for (int j = 0; j < kTanks; ++j) {
    c.Nbar_sl(j) = 2 * p.zeta_s(j) * p.omega_s(j);
    c.N_sl(j) = p.omega_s(j) * p.omega_s(j);
    c.Ubar_sl(j) = p.x_cg - p.x_s(j);
    for (int k = 0; k < kModes; ++k) {
      c.Gbar_sl(j, k) = p.Y_s(k, j);
      c.G_sl(j, k) = c.U_t * p.Yp_s(k, j);  // E1: U_l read as U_t
    }
  }

  const double qSV = aeroRateFactor(qS, p.V);
  for (int i = 0; i < kModes; ++i) {
    const double Ti = p.T(i);
    c.Gbar_bl(i) = 2 * p.zeta_b(i) * p.omega_b(i) + qSV / Ti * p.C_dbl(i, i);  // E5: ii entries
    c.G_bl(i) = p.omega_b(i) * p.omega_b(i) - qS / Ti * p.C_bl(i, i);
    c.B_bl(i) = p.F_c * p.Y_E(i) / Ti;
    c.D_E(i) = n * (mEl * p.Y_E(i) - p.I_E * p.Yp_E(i)) / Ti;
    c.G_E(i) = variant == Variant::Literal1967
                   ? n * (p.m_E * (p.l_E + lever) * p.Y_E(i) - mEl * lever * p.Yp_E(i)) / Ti
                   : 0.0;  // E4: modes orthogonal to the locked vehicle
    c.N_alpha(i) = qS / Ti * p.C_Abl(i);
    for (int k = 0; k < kTanks; ++k) {
      c.Nbar_bl(i, k) = p.m_s(k) * p.Y_s(i, k) / Ti;
      c.N_bl(i, k) = c.U_t * p.m_s(k) * p.Yp_s(i, k) / Ti;
    }
    for (int k = 0; k < kModes; ++k) {
      c.N_eta(i, k) = k == i ? 0.0 : qS / Ti * p.C_bl(i, k);
      c.N_etadot(i, k) = k == i ? 0.0 : qSV / Ti * p.C_dbl(i, k);
    }
  }

  c.Nbar_E = 2 * p.zeta_E * p.omega_E;
  c.N_E = p.omega_E * p.omega_E;
  const double sign = variant == Variant::Literal1967 ? -1.0 : 1.0;  // E3: + I_E
  c.J_E = (mEl * lever + sign * p.I_E) / p.I_E;
  c.L_E = mEl / p.I_E;
  c.P_E = c.U_t * c.L_E;
  c.K_E = (mEl * p.Y_E - p.I_E * p.Yp_E) / p.I_E;

  c.V = p.V;
  c.q = p.q;
  c.chi_c = p.chi_c;
  c.altitude = p.altitude;
  c.mach = p.mach;
  c.l_a = p.x_cg - p.x_a;
  c.Y_a = p.Y_a;
  c.Yp_a = p.Yp_a;
  c.Yp_G = p.Yp_G;
  c.Yp_RG = p.Yp_RG;
  c.Mp_alpha = p.Mp_alpha;
  c.Mp_beta = p.Mp_beta;
  c.Mp_eta = p.Mp_eta;
  c.qS_m = qS / p.m;
  c.qS_I = qS / p.I;
  c.x_cg = p.x_cg;
  c.nI_E = n * p.I_E;
  c.m = p.m;
  c.I = p.I;
  c.T = p.T;
  c.m_s = p.m_s;
  return c;
}

}  // namespace lvsim
