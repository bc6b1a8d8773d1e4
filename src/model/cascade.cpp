#include "lvsim/model/cascade.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lvsim {

namespace {

double conditionNumber(const Mat3& A) {
  Eigen::JacobiSVD<Mat3> svd(A);
  const auto& s = svd.singularValues();
  return s(2) > 0 ? s(0) / s(2) : std::numeric_limits<double>::infinity();
}

// The Q pivot A_ee A_se^-1 A_ss - A_es and its inverse in long double, rounded once. At some
// nodes the pivot cancels to a few digits: computed in double, that rounding made the cascade
// differ from the LU solve by up to 1e-11 of its componentwise error scale (the small test vehicle
// at t = 80 s, tests/io/test_data_program.cpp). Its inputs may be double: measured under 1e-13
// relative perturbations of every Section 2 coefficient (200 draws), the whole elimination in
// long double and only this step in long double give the same spread of that error (median 3.0e-13
// and 3.1e-13 of the scale, max 1.06e-12 and 0.94e-12), everything in double median 2.2e-12, max
// 1.0e-11 (docs/performance.md, "RKG exact").
Mat3 qPivotInverse(const Mat3& Kslosh, const Mat3& A_ss, const Mat3& A_es, double t, bool check_conditioning) {
  using LMat3 = Eigen::Matrix<long double, 3, 3>;
  LMat3 Qm_inv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      long double s = -static_cast<long double>(A_es(i, j));
      for (int k = 0; k < 3; ++k) s += static_cast<long double>(Kslosh(i, k)) * static_cast<long double>(A_ss(k, j));
      Qm_inv(i, j) = s;
    }
  if (check_conditioning && conditionNumber(Qm_inv.cast<double>()) > 1e14)
    throw std::domain_error("cascade Q matrix is singular at t = " + std::to_string(t) + " s");
  return Qm_inv.inverse().cast<double>();
}

}  // namespace

bool cascadeKUsed(int n) { return n >= 67 && n <= 163 && !(n >= 74 && n <= 85); }

CascadeCoefficients computeCascade(const Section2& c, bool locked, bool check_conditioning) {
  CascadeCoefficients out;
  computeCascade(c, locked, out, check_conditioning);
  return out;
}

void computeCascade(const Section2& c, bool locked, CascadeCoefficients& out, bool check_conditioning) {
  out.locked = locked;
  out.cond_A_se = 0;
  auto& K = out.K;
  // Held on the stop the engine columns vanish: B_E = C_E = D_E = 0 in every closed form.
  const double B_E = locked ? 0.0 : c.B_E, C_E = locked ? 0.0 : c.C_E, L_E = c.L_E, J_E = c.J_E;
  const Vec3 D_E = locked ? Vec3::Zero() : Vec3(c.D_E);
  const Vec3& K_E = c.K_E;
  const Vec3& Nbar_tl = c.Nbar_tl;

  const double kappa = 1.0 / (1.0 - B_E * L_E);
  const double d = 1.0 + C_E * J_E * kappa;
  const double K130 = kappa * B_E * J_E;
  Vec3 e, K124, K127, K131, K134, u;  // rows of the phi'' and Y'' back-substitution
  for (int k = 0; k < 3; ++k) {
    e(k) = c.G_E(k) - D_E(k) * J_E * kappa;
    K124(k) = C_E * K_E(k) * kappa / d;
    K127(k) = (c.Nbar_rl(k) - C_E * L_E * kappa * Nbar_tl(k)) / d;
    K131(k) = kappa * B_E * K_E(k);
    K134(k) = kappa * Nbar_tl(k);
    u(k) = c.Ubar_sl(k) + K130;
  }

  K[86] = B_E * c.Nbar_E, K[87] = B_E * c.N_E, K[88] = B_E * c.P_E;
  K[89] = C_E * c.Nbar_E, K[90] = C_E * c.N_E, K[91] = C_E * c.P_E;
  for (int i = 0; i < kModes; ++i) {
    K[92 + 3 * i] = D_E(i) * c.Nbar_E, K[93 + 3 * i] = D_E(i) * c.N_E, K[94 + 3 * i] = D_E(i) * c.P_E;
    K[102 + i] = D_E(i) * L_E * kappa;
  }
  K[101] = C_E * L_E * kappa;
  K[105] = kappa;
  K[123] = 1.0 / d;
  K[130] = K130;
  for (int k = 0; k < 3; ++k) {
    K[124 + k] = K124(k), K[127 + k] = K127(k), K[131 + k] = K131(k), K[134 + k] = K134(k);
    K[108 + k] = e(k) / d;
    K[111 + k] = u(k) / d;
  }

  // The four 3x3 blocks left after eliminating beta'', Y'' and phi'' (notes §4, steps 1-3).
  Mat3 A_ee, A_es, A_se, A_ss;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double I = i == j ? 1.0 : 0.0;
      A_ee(i, j) = I - kappa * D_E(i) * K_E(j) - e(i) * K124(j);
      A_es(i, j) = c.Nbar_bl(i, j) + kappa * L_E * D_E(i) * Nbar_tl(j) - e(i) * K127(j);
      A_se(i, j) = c.Gbar_sl(i, j) + K131(j) - u(i) * K124(j);
      A_ss(i, j) = I - K134(j) - u(i) * K127(j);
    }

  if (check_conditioning) {
    out.cond_A_se = conditionNumber(A_se);
    if (!std::isfinite(out.cond_A_se) || out.cond_A_se > 1e12)
      throw std::domain_error("slosh-station pivot matrix A_se is singular (cond = " +
                              std::to_string(out.cond_A_se) + ") at t = " + std::to_string(c.t) + " s");
  }
  const Mat3 A_se_inv = A_se.inverse();
  const Mat3 Keta = -A_se_inv * A_ss;  // B.30, row = mode i
  const Mat3 Kslosh = A_ee * A_se_inv; // B.26-B.28
  const Mat3 Qm = qPivotInverse(Kslosh, A_ss, A_es, c.t, check_conditioning);

  const int etaK[3][3] = {{106, 107, 67}, {68, 69, 70}, {71, 72, 73}};  // notes E25
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      K[etaK[i][j]] = Keta(i, j);
      K[114 + 3 * i + j] = Kslosh(i, j);
      out.C(j, i) = -A_se_inv(i, j);
      out.Q[1 + 3 * j + i] = Qm(i, j);  // column-major
    }
  for (int k = 0; k < 3; ++k) {
    K[137 + k] = c.Y_a(k);
    K[140 + k] = c.U_t * c.Yp_a(k);
    K[143 + k] = c.Yp_G(k);
    K[146 + k] = c.Yp_RG(k);
    K[149 + k] = c.N_alpha(k);
  }
  K[152] = c.N_eta(0, 1), K[153] = c.N_eta(0, 2), K[154] = c.N_eta(1, 0);
  K[155] = c.N_eta(1, 2), K[156] = c.N_eta(2, 0), K[157] = c.N_eta(2, 1);
  K[158] = c.N_etadot(0, 1), K[159] = c.N_etadot(0, 2), K[160] = c.N_etadot(1, 0);
  K[161] = c.N_etadot(1, 2), K[162] = c.N_etadot(2, 0), K[163] = c.N_etadot(2, 1);
}

Vec9 cascadeAccelerations(const CascadeCoefficients& k, const Section2& c, const Vec9& q, const Vec9& qd,
                          double beta_A, double alpha, const RigidAero& aero, GimbalMode mode,
                          double beta_max) {
  const auto& K = k.K;
  const bool stuck = mode != GimbalMode::Free;
  const double beta = stuck ? stopSide(mode) * beta_max : q(kBeta);
  const double betad = stuck ? 0.0 : qd(kBeta), db = beta - beta_A, phi = q(kPhi);
  const double e1 = q(kEta), e2 = q(kEta + 1), e3 = q(kEta + 2);
  const double ed1 = qd(kEta), ed2 = qd(kEta + 1), ed3 = qd(kEta + 2);
  const auto ys = q.segment<kTanks>(kYs);
  const auto ysd = qd.segment<kTanks>(kYs);
  const Vec3 eta(e1, e2, e3);

  double F[25];  // F[1..24], each written before it is read (no zero fill: 30 instructions per call)
  F[1] = c.U_t * phi + aero.Y + c.B_t * beta + c.G_tl.dot(eta) - K[86] * betad - K[87] * db - K[88] * phi;
  F[2] = aero.phi - c.B_r * beta + c.N_rl.dot(ys) + c.G_rl.dot(eta) - K[89] * betad - K[90] * db -
         K[91] * phi;
  F[3] = -c.Gbar_bl(0) * ed1 - c.G_bl(0) * e1 + c.B_bl(0) * beta - K[92] * betad - K[93] * db - K[94] * phi +
         c.N_bl.row(0).dot(ys) + K[149] * alpha + K[152] * e2 + K[153] * e3 - K[158] * ed2 - K[159] * ed3;
  F[4] = -c.Gbar_bl(1) * ed2 - c.G_bl(1) * e2 + c.B_bl(1) * beta - K[95] * betad - K[96] * db - K[97] * phi +
         c.N_bl.row(1).dot(ys) + K[150] * alpha + K[154] * e1 + K[155] * e3 - K[160] * ed1 - K[161] * ed3;
  F[5] = -c.Gbar_bl(2) * ed3 - c.G_bl(2) * e3 + c.B_bl(2) * beta - K[98] * betad - K[99] * db -
         K[100] * phi + c.N_bl.row(2).dot(ys) + K[151] * alpha + K[156] * e1 + K[157] * e2 - K[162] * ed1 -
         K[163] * ed2;
  for (int j = 0; j < 3; ++j)
    F[6 + j] = -c.Nbar_sl(j) * ysd(j) - c.N_sl(j) * ys(j) + c.U_t * phi + c.G_sl.row(j).dot(eta);

  F[9] = F[2] + K[101] * F[1];
  for (int i = 0; i < 3; ++i) F[10 + i] = F[3 + i] + K[102 + i] * F[1];
  for (int j = 0; j < 3; ++j) F[13 + j] = F[6 + j] - K[105] * F[1];
  for (int i = 0; i < 3; ++i) F[16 + i] = F[10 + i] + K[108 + i] * F[9];
  for (int j = 0; j < 3; ++j) F[19 + j] = F[13 + j] + K[111 + j] * F[9];
  for (int i = 0; i < 3; ++i)
    F[22 + i] = K[114 + 3 * i] * F[19] + K[115 + 3 * i] * F[20] + K[116 + 3 * i] * F[21] - F[16 + i];

  Vec9 a;
  const auto& Q = k.Q;
  a(kYs) = Q[1] * F[22] + Q[4] * F[23] + Q[7] * F[24];      // B.29a
  a(kYs + 1) = Q[2] * F[22] + Q[5] * F[23] + Q[8] * F[24];  // B.29b
  a(kYs + 2) = Q[3] * F[22] + Q[6] * F[23] + Q[9] * F[24];  // B.29c
  const double s1 = a(kYs), s2 = a(kYs + 1), s3 = a(kYs + 2);
  const auto& C = k.C;
  a(kEta) = K[106] * s1 + K[107] * s2 + K[67] * s3 - C(0, 0) * F[19] - C(1, 0) * F[20] - C(2, 0) * F[21];
  a(kEta + 1) = K[68] * s1 + K[69] * s2 + K[70] * s3 - C(0, 1) * F[19] - C(1, 1) * F[20] - C(2, 1) * F[21];
  a(kEta + 2) = K[71] * s1 + K[72] * s2 + K[73] * s3 - C(0, 2) * F[19] - C(1, 2) * F[20] - C(2, 2) * F[21];
  const double n1 = a(kEta), n2 = a(kEta + 1), n3 = a(kEta + 2);
  a(kPhi) = K[123] * F[9] + K[124] * n1 + K[125] * n2 + K[126] * n3 + K[127] * s1 + K[128] * s2 +
            K[129] * s3;  // B.31
  a(kY) = K[105] * F[1] - K[130] * a(kPhi) + K[131] * n1 + K[132] * n2 + K[133] * n3 - K[134] * s1 -
          K[135] * s2 - K[136] * s3;  // B.32
  a(kBeta) = stuck ? 0.0
                   : -c.Nbar_E * betad - c.N_E * db - c.J_E * a(kPhi) + c.K_E(0) * n1 + c.K_E(1) * n2 +
                         c.K_E(2) * n3 + c.L_E * a(kY) - c.P_E * phi;  // B.33
  return a;
}

Sensors cascadeSensors(const CascadeCoefficients& k, const Section2& c, const Vec9& q, const Vec9& qd,
                       const Vec9& qdd, double alpha) {
  const auto& K = k.K;
  Sensors s;
  s.accel = qdd(kY) - c.l_a * qdd(kPhi) + K[137] * qdd(kEta) + K[138] * qdd(kEta + 1) +
            K[139] * qdd(kEta + 2) - c.U_t * q(kPhi) - K[140] * q(kEta) - K[141] * q(kEta + 1) -
            K[142] * q(kEta + 2);  // B.34
  s.phi_i = q(kPhi) + K[143] * q(kEta) + K[144] * q(kEta + 1) + K[145] * q(kEta + 2);       // B.35
  s.rate = qd(kPhi) + K[146] * qd(kEta) + K[147] * qd(kEta + 1) + K[148] * qd(kEta + 2);    // B.36
  s.bending_moment = c.Mp_alpha * alpha + c.Mp_beta * q(kBeta) + c.Mp_eta.dot(qdd.segment<kModes>(kEta));
  return s;
}

const char* cascadeKUnits(int n) {
  if (!cascadeKUsed(n)) return "";
  // F1 and F6..F8 are in m/s^2, F2 in 1/s^2, F3..F5 in m/s^2 (eta in metres at the nose).
  if (n == 86 || n == 92 || n == 95 || n == 98) return "m/s";
  if ((n >= 87 && n <= 88) || (n >= 93 && n <= 94) || (n >= 96 && n <= 97) || (n >= 99 && n <= 100))
    return "m/s^2";
  if (n == 89) return "1/s";
  if (n == 90 || n == 91 || (n >= 140 && n <= 142) || (n >= 152 && n <= 157)) return "1/s^2";
  if (n == 101 || (n >= 124 && n <= 129) || (n >= 143 && n <= 148)) return "1/m";
  if ((n >= 108 && n <= 113) || n == 130) return "m";
  if (n >= 149 && n <= 151) return "m/s^2/rad";
  if (n >= 158 && n <= 163) return "1/s";
  return "1";  // K67..73, K102..107, K114..123, K131..139
}

}  // namespace lvsim
