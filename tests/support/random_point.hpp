#pragma once
// Random but physically plausible PhysicalPoints (a Saturn-like vehicle with perturbed data) for
// property tests of the coefficient algebra.
#include <cmath>
#include <random>

#include "lvsim/model/coefficients.hpp"

namespace lvsim::test {

// Raises m, I and T_i so that diag(m, I, T) minus the slosh and engine couplings (the Schur
// complement of the kinetic-energy matrix after eliminating Ys and beta) is diagonally dominant:
// a sufficient condition for a real, positive-definite kinetic energy.
inline void makeKineticEnergyPositive(PhysicalPoint& p) {
  Eigen::Matrix<double, 5, 1> need = Eigen::Matrix<double, 5, 1>::Zero();
  for (int j = 0; j < 3; ++j) {
    Eigen::Matrix<double, 5, 1> w;
    w << 1, p.x_s(j) - p.x_cg, p.Y_s(0, j), p.Y_s(1, j), p.Y_s(2, j);
    need += p.m_s(j) * w.cwiseAbs() * w.cwiseAbs().sum();
  }
  Eigen::Matrix<double, 5, 1> b;
  const double n = p.n_E, mEl = p.m_E * p.l_E;
  b << -n * mEl, n * (p.I_E + mEl * (p.x_cg - p.x_E)), n * (p.I_E * p.Yp_E(0) - mEl * p.Y_E(0)),
      n * (p.I_E * p.Yp_E(1) - mEl * p.Y_E(1)), n * (p.I_E * p.Yp_E(2) - mEl * p.Y_E(2));
  need += b.cwiseAbs() * b.cwiseAbs().sum() / (n * p.I_E);
  p.m += need(0);
  p.I += need(1);
  for (int i = 0; i < 3; ++i) p.T(i) += need(2 + i);
}

inline PhysicalPoint randomPhysicalPoint(std::mt19937_64& rng) {
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  PhysicalPoint p;
  p.t = U(0, 160);
  p.m = U(0.8e6, 2.9e6);
  p.I = U(4e8, 9e8);
  p.x_cg = U(25, 45);
  p.F = U(3.2e7, 4.0e7);
  p.F_c = 0.8 * p.F;
  p.D = U(0, 1.2e6);
  p.V = U(1, 2400);
  p.q = U(0, 3.6e4);
  p.S_A = 79.46;
  p.C_Nalpha = U(3.5, 5.5);
  p.x_cp = U(25, 50);
  p.chi_c = U(0, 1.2);
  p.n_E = 4;
  p.m_E = U(7000, 9000);
  p.l_E = U(1.0, 2.5);
  p.I_E = p.m_E * p.l_E * p.l_E * U(1.05, 2.0);  // I_E >= m_E l_E^2 about the gimbal
  p.x_E = 0;
  p.zeta_E = U(0.1, 0.5);
  p.omega_E = U(30, 80);
  // Tanks near the Saturn V stations (S-IC fuel, S-IC LOX, S-II LOX), well apart.
  const double x_tank[3] = {8, 26, 46};
  for (int j = 0; j < 3; ++j) {
    p.m_s(j) = U(1e4, 2e5);
    p.x_s(j) = x_tank[j] + U(-3, 3);
    p.omega_s(j) = U(1.8, 4.0);
    p.zeta_s(j) = U(0.005, 0.02);
  }
  for (int i = 0; i < 3; ++i) {
    p.omega_b(i) = U(6, 30) * (i + 1);
    p.zeta_b(i) = U(0.005, 0.02);
    p.T(i) = U(2e5, 8e5);
    p.Y_E(i) = U(-1.5, 1.5);
    p.Yp_E(i) = U(-0.1, 0.1);
    p.Y_a(i) = U(-1, 1);
    p.Yp_a(i) = U(-0.1, 0.1);
    p.Yp_G(i) = U(-0.1, 0.1);
    p.Yp_RG(i) = U(-0.1, 0.1);
    p.C_Nbl(i) = U(-0.5, 0.5);
    p.C_mbl(i) = U(-20, 20);
    p.C_Abl(i) = U(-3, 3);
    p.Mp_eta(i) = U(-1e6, 1e6);
    for (int k = 0; k < 3; ++k) {
      // Smooth free-free-like shapes over a 110 m body: distinct values at the tank stations.
      const double w = (i + 1.5) * M_PI / 110.0, ph = U(-0.2, 0.2);
      p.Y_s(i, k) = std::cos(w * p.x_s(k) + ph);
      p.Yp_s(i, k) = -w * std::sin(w * p.x_s(k) + ph);
      p.C_bl(i, k) = U(-0.3, 0.3);
      p.C_dbl(i, k) = U(-3, 3);
    }
  }
  makeKineticEnergyPositive(p);
  p.x_a = U(20, 90);
  p.Mp_alpha = U(-1e8, 1e8);
  p.Mp_beta = U(-1e8, 1e8);
  return p;
}

inline Vec9 randomVec9(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec9 v;
  for (int i = 0; i < kDof; ++i) v(i) = u(rng);
  return v;
}

}  // namespace lvsim::test
