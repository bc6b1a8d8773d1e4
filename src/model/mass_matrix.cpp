#include "lvsim/model/mass_matrix.hpp"

#include <algorithm>

namespace lvsim {

RigidAero linearRigidAero(const Section2& c, double alpha) { return {c.A_t * alpha, -c.A_r * alpha}; }

double angleOfAttack(const Section2& c, const Vec9& q, const Vec9& qd, double alpha_w, double v_floor) {
  return q(kPhi) - qd(kY) / std::max(c.V, v_floor) + alpha_w;
}

MassSystem assembleMassSystem(const Section2& c, const Vec9& q, const Vec9& qd, double beta_A,
                              double alpha, const RigidAero& aero, GimbalMode mode, double beta_max) {
  return {assembleMassMatrix(c, mode), assembleForcing(c, q, qd, beta_A, alpha, aero, mode, beta_max)};
}

Mat9 assembleMassMatrix(const Section2& c, GimbalMode mode) {
  Mat9 M;
  M.setIdentity();
  // Rows as Section 2 with the second derivatives moved to the left (notes §3 table).
  M(kBeta, kY) = -c.L_E;
  M(kBeta, kPhi) = c.J_E;
  M(kY, kBeta) = -c.B_E;
  M(kPhi, kBeta) = -c.C_E;
  for (int k = 0; k < kModes; ++k) M(kBeta, kEta + k) = -c.K_E(k);
  for (int l = 0; l < kTanks; ++l) {
    M(kY, kYs + l) = c.Nbar_tl(l);
    M(kPhi, kYs + l) = -c.Nbar_rl(l);
  }
  for (int i = 0; i < kModes; ++i) {
    M(kEta + i, kBeta) = -c.D_E(i);
    M(kEta + i, kPhi) = -c.G_E(i);
    for (int l = 0; l < kTanks; ++l) M(kEta + i, kYs + l) = c.Nbar_bl(i, l);
  }
  for (int j = 0; j < kTanks; ++j) {
    M(kYs + j, kY) = 1.0;
    M(kYs + j, kPhi) = -c.Ubar_sl(j);
    for (int k = 0; k < kModes; ++k) M(kYs + j, kEta + k) = c.Gbar_sl(j, k);
  }
  if (mode != GimbalMode::Free) {
    M.row(kBeta).setZero();
    M.col(kBeta).setZero();
    M(kBeta, kBeta) = 1.0;
  }
  return M;
}

Vec9 assembleForcing(const Section2& c, const Vec9& q, const Vec9& qd, double beta_A, double alpha,
                     const RigidAero& aero, GimbalMode mode, double beta_max) {
  const bool stuck = mode != GimbalMode::Free;
  const double beta = stuck ? stopSide(mode) * beta_max : q(kBeta);
  const double phi = q(kPhi);
  const auto eta = q.segment<kModes>(kEta);
  const auto etad = qd.segment<kModes>(kEta);
  const auto ys = q.segment<kTanks>(kYs);
  const auto ysd = qd.segment<kTanks>(kYs);
  Vec9 f;
  f(kBeta) = stuck ? 0.0 : -c.Nbar_E * qd(kBeta) - c.N_E * (beta - beta_A) - c.P_E * phi;
  f(kY) = c.U_t * phi + aero.Y + c.B_t * beta + c.G_tl.dot(eta);
  f(kPhi) = aero.phi - c.B_r * beta + c.N_rl.dot(ys) + c.G_rl.dot(eta);
  for (int i = 0; i < kModes; ++i) {
    f(kEta + i) = -c.Gbar_bl(i) * etad(i) - c.G_bl(i) * eta(i) + c.B_bl(i) * beta +
                  c.N_bl.row(i).dot(ys) + c.N_alpha(i) * alpha + c.N_eta.row(i).dot(eta) -
                  c.N_etadot.row(i).dot(etad);
  }
  for (int j = 0; j < kTanks; ++j) {
    f(kYs + j) = -c.Nbar_sl(j) * ysd(j) - c.N_sl(j) * ys(j) + c.U_t * phi + c.G_sl.row(j).dot(eta);
  }
  return f;
}

Vec9 solveAccelerations(const MassSystem& sys) { return sys.M.partialPivLu().solve(sys.f); }

Mat9 scaledMassMatrix(const Section2& c, const Mat9& M) {
  Vec9 d;
  d << c.nI_E, c.m, c.I, c.T(0), c.T(1), c.T(2), c.m_s(0), c.m_s(1), c.m_s(2);
  return d.asDiagonal() * M;
}

Sensors sensorSignals(const Section2& c, const Vec9& q, const Vec9& qd, const Vec9& qdd, double alpha) {
  const auto eta = q.segment<kModes>(kEta);
  const auto etad = qd.segment<kModes>(kEta);
  const auto etadd = qdd.segment<kModes>(kEta);
  Sensors s;
  // E6: the tilt term uses eta (not eta'), as B.34 has it.
  s.accel = qdd(kY) - c.l_a * qdd(kPhi) + c.Y_a.dot(etadd) - c.U_t * (q(kPhi) + c.Yp_a.dot(eta));
  s.phi_i = q(kPhi) + c.Yp_G.dot(eta);
  s.rate = qd(kPhi) + c.Yp_RG.dot(etad);
  s.bending_moment = c.Mp_alpha * alpha + c.Mp_beta * q(kBeta) + c.Mp_eta.dot(etadd);
  return s;
}

Vec9 momentumImpact(const Mat9& M_free, const Vec9& qd) {
  Vec9 e = Vec9::Zero();
  e(kBeta) = 1.0;
  const Vec9 g = M_free.partialPivLu().solve(e);
  return qd - (qd(kBeta) / g(kBeta)) * g;
}

}  // namespace lvsim
