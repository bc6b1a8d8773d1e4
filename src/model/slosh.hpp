#pragma once
// First-mode equivalent mechanical (spring-mass) slosh model of a flat-bottom upright cylindrical
// tank: NASA SP-106 (Abramson 1966) Table 6.1 / Dodge 2000. Stations x grow forward; the liquid
// surface is above (forward of) the tank bottom. The axial acceleration a replaces g.
namespace lvsim {

// xi_1: first root of J1'(x) = 0.
inline constexpr double kXi1 = 1.8411837813406593;

struct SloshTank {
  double R = 0;         // inner radius (m), > 0
  double length = 0;    // cylinder length available to the liquid (m), > 0
  double x_bottom = 0;  // station of the flat bottom (m)
  double rho = 0;       // liquid density (kg/m^3), > 0
};

struct SloshParameters {
  double h = 0;            // liquid height (m), 0 if empty
  double m_F = 0;          // liquid mass (kg)
  double x_liquid_cg = 0;  // station of the liquid CG, x_bottom + h / 2 (m)
  double m_1 = 0;          // first-mode slosh mass, the seed's m_s (kg)
  double omega_1 = 0;      // first-mode frequency, the seed's omega_s (rad/s); N_sl = omega_1^2
  double H_1 = 0;          // height of m_1 above the liquid CG (m), may be negative
  double x_s = 0;          // station of m_1, x_liquid_cg + H_1 (m)
  double m_0 = 0;          // fixed (non-sloshing) mass m_F - m_1 (kg); higher modes are folded in
  double x_0 = 0;          // station of m_0 so that m_0 x_0 + m_1 x_s = m_F x_liquid_cg (m)
};

// m_F / (rho pi R^2). Throws std::invalid_argument for a bad tank, m_F < 0 or non-finite, or an
// overfull tank (height above tank.length).
double liquidHeight(const SloshTank& tank, double m_F);

// Spring-mass model for liquid height h and axial acceleration a (m/s^2, > 0):
//   omega_1^2 = (a xi_1 / R) tanh(xi_1 h / R)
//   m_1 / m_F = 2 tanh(xi_1 h / R) / [(xi_1 h / R)(xi_1^2 - 1)]
//   H_1 = h / 2 - (2 R / xi_1) tanh(xi_1 h / (2 R))
// H_1 places m_1 where the pendulum model puts its bob: the hydrodynamic force acts a / omega_1^2
// (the pendulum length) higher, and the apparent-gravity moment m_1 a Y_s (the seed's U_t m_s terms)
// supplies the difference. h <= 0: empty tank, all masses 0, omega_1 = 0, stations at x_bottom.
// Throws std::invalid_argument for a bad tank, non-finite h, a <= 0, or h > tank.length (overfull).
SloshParameters sloshModel(const SloshTank& tank, double h, double a);

// Same, with the liquid given by mass: sloshModel(tank, liquidHeight(tank, m_F), a).
SloshParameters sloshModelFromMass(const SloshTank& tank, double m_F, double a);

}  // namespace lvsim
