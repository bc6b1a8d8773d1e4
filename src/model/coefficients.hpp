#pragma once
// Section 2 of the seed: the physical quantities at one flight time (PhysicalPoint) and the
// equation coefficients computed from them (Section2). Names follow the seed's nomenclature;
// docs/symbols.md maps every symbol to its code name. Conventions: equations-notes §1
// (x forward from the gimbal plane, phi > 0 nose to +Y, beta > 0 thrust to +Y, l_E = x_E - x_EG > 0).
#include <tuple>

#include "lvsim/model/dof.hpp"

namespace lvsim {

// Everything the coefficients depend on at one time point (the Data Program's evaluated inputs).
// Mode values: index i is the mode, j the slosh tank.
struct PhysicalPoint {
  double t = 0;
  // Trajectory, propulsion, mass properties, aerodynamics.
  double F = 0, F_c = 0, D = 0, m = 0, I = 0, x_cg = 0;
  double q = 0, V = 0, mach = 0, altitude = 0, chi_c = 0;
  double S_A = 0, C_Nalpha = 0, x_cp = 0;
  // Gimballed control engines (per engine; F_c is the total of the n_E engines).
  int n_E = 4;
  double m_E = 0, l_E = 0, I_E = 0, x_E = 0, zeta_E = 0, omega_E = 0;
  // Slosh tanks.
  Vec3 m_s = Vec3::Zero(), x_s = Vec3::Zero(), omega_s = Vec3::Zero(), zeta_s = Vec3::Zero();
  // Bending modes: frequency, damping, generalized mass (nose-normalised, Y_i(nose) = 1).
  Vec3 omega_b = Vec3::Zero(), zeta_b = Vec3::Zero(), T = Vec3::Ones();
  Vec3 Y_E = Vec3::Zero(), Yp_E = Vec3::Zero();  // Y_i(x_E), Y_i'(x_E)
  Mat3 Y_s = Mat3::Zero(), Yp_s = Mat3::Zero();  // (i, j): Y_i(x_sj), Y_i'(x_sj)
  // Sensors: accelerometer x_a, position gyro x_G, rate gyro x_RG.
  double x_a = 0, x_G = 0, x_RG = 0;
  Vec3 Y_a = Vec3::Zero(), Yp_a = Vec3::Zero(), Yp_G = Vec3::Zero(), Yp_RG = Vec3::Zero();
  // Aerodynamic integrals over the body (1/rad, m/rad ...), Section 2 definitions.
  Vec3 C_Nbl = Vec3::Zero(), C_mbl = Vec3::Zero(), C_Abl = Vec3::Zero();
  Mat3 C_bl = Mat3::Zero(), C_dbl = Mat3::Zero();  // (i, k)
  // Bending moment at the chosen station: BM = M'_alpha alpha + M'_beta beta + sum M'_i eta_i''.
  double x_bm = 0, Mp_alpha = 0, Mp_beta = 0;
  Vec3 Mp_eta = Vec3::Zero();
};

// The Section 2 coefficients at one time (all in SI; the seed's K1..K66 block).
struct Section2 {
  double t = 0;
  // Translation (Y'' equation).
  double U_t = 0, A_t = 0, B_t = 0, B_E = 0;
  Vec3 G_tl = Vec3::Zero(), Nbar_tl = Vec3::Zero();
  // Rotation (phi'' equation).
  double A_r = 0, B_r = 0, C_E = 0;
  Vec3 Nbar_rl = Vec3::Zero(), N_rl = Vec3::Zero(), G_rl = Vec3::Zero();
  // Slosh (Ys_j'' equations); matrices indexed (tank j, mode k).
  Vec3 Nbar_sl = Vec3::Zero(), N_sl = Vec3::Zero(), Ubar_sl = Vec3::Zero();
  Mat3 Gbar_sl = Mat3::Zero(), G_sl = Mat3::Zero();
  // Bending (eta_i'' equations); matrices indexed (mode i, tank or mode k).
  Vec3 Gbar_bl = Vec3::Zero(), G_bl = Vec3::Zero(), B_bl = Vec3::Zero(), D_E = Vec3::Zero(),
       G_E = Vec3::Zero(), N_alpha = Vec3::Zero();
  Mat3 Nbar_bl = Mat3::Zero(), N_bl = Mat3::Zero(), N_eta = Mat3::Zero(), N_etadot = Mat3::Zero();
  // Gimballed engine (beta'' equation).
  double Nbar_E = 0, N_E = 0, J_E = 0, L_E = 0, P_E = 0;
  Vec3 K_E = Vec3::Zero();
  // Angle of attack, dynamic pressure, trajectory for the wind angle.
  double V = 0, q = 0, chi_c = 0, altitude = 0, mach = 0;
  // Instruments (B.34-B.36): l_a = x_cg - x_a; Y_i(x_a), Y_i'(x_a), Y_i'(x_G), Y_i'(x_RG).
  double l_a = 0;
  Vec3 Y_a = Vec3::Zero(), Yp_a = Vec3::Zero(), Yp_G = Vec3::Zero(), Yp_RG = Vec3::Zero();
  // Bending moment coefficients.
  double Mp_alpha = 0, Mp_beta = 0;
  Vec3 Mp_eta = Vec3::Zero();
  // Rigid-body aero pieces for the nonlinear option: q S_A/m, q S_A/I, x_cg.
  double qS_m = 0, qS_I = 0, x_cg = 0;
  // Row scaling D = diag(n_E I_E, m, I, T_i, m_sj) that makes D*M the kinetic-energy matrix.
  double nI_E = 0, m = 0, I = 0;
  Vec3 T = Vec3::Ones(), m_s = Vec3::Zero();
};

// Computes every Section 2 coefficient (resolved typos E1, E2, E5, E6; variant E3/E4).
Section2 computeSection2(const PhysicalPoint& p, Variant variant);

// Metadata of one scalar field of Section2 for tables and files. i, k: 1-based element indices
// (0 when the field is a scalar or a vector).
struct FieldInfo {
  const char* name;
  const char* units;
  const char* long_name;
  int i = 0, k = 0;
};

namespace detail {
template <class Fn, class... S>
struct Section2Visitor {
  Fn& fn;
  std::tuple<S&...> s;
  template <class Member>
  void scalar(const char* n, const char* u, const char* d, Member mp) {
    std::apply([&](auto&... x) { fn(FieldInfo{n, u, d}, (x.*mp)...); }, s);
  }
  template <class Member>
  void vec(const char* n, const char* u, const char* d, Member mp) {
    for (int i = 0; i < 3; ++i)
      std::apply([&](auto&... x) { fn(FieldInfo{n, u, d, i + 1}, (x.*mp)(i)...); }, s);
  }
  template <class Member>
  void mat(const char* n, const char* u, const char* d, Member mp) {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        std::apply([&](auto&... x) { fn(FieldInfo{n, u, d, i + 1, k + 1}, (x.*mp)(i, k)...); }, s);
  }
};
}  // namespace detail

// Calls fn(FieldInfo, double&...) for every scalar of one or more Section2 objects in a fixed
// order (one field list serves interpolation, HDF5 output and listings). Excludes t.
template <class Fn, class... S>
void visitSection2(Fn&& fn, S&... s) {
  detail::Section2Visitor<Fn, S...> v{fn, std::tie(s...)};
  using C = Section2;
  v.scalar("U_t", "m/s^2", "axial acceleration (F-D)/m", &C::U_t);
  v.scalar("A_t", "m/s^2/rad", "translational aero coefficient q S_A C_Nalpha/m", &C::A_t);
  v.scalar("B_t", "m/s^2/rad", "translational control coefficient F_c/m", &C::B_t);
  v.scalar("B_E", "m", "engine inertial coupling n_E m_E l_E/m", &C::B_E);
  v.vec("G_tl", "1/s^2", "bending coupling in translation", &C::G_tl);
  v.vec("Nbar_tl", "1", "slosh mass ratio m_s/m", &C::Nbar_tl);
  v.scalar("A_r", "1/s^2", "rotational aero coefficient q S_A C_Nalpha (x_cg-x_cp)/I", &C::A_r);
  v.scalar("B_r", "1/s^2", "control moment coefficient F_c (x_cg-x_E)/I", &C::B_r);
  v.scalar("C_E", "1", "engine inertial coupling in rotation", &C::C_E);
  v.vec("Nbar_rl", "1/m", "slosh inertial coupling in rotation", &C::Nbar_rl);
  v.vec("N_rl", "1/(m s^2)", "slosh apparent-gravity coupling in rotation U_t m_s/I", &C::N_rl);
  v.vec("G_rl", "1/(m s^2)", "bending coupling in rotation", &C::G_rl);
  v.vec("Nbar_sl", "1/s", "slosh damping 2 zeta_s omega_s", &C::Nbar_sl);
  v.vec("N_sl", "1/s^2", "slosh stiffness omega_s^2", &C::N_sl);
  v.vec("Ubar_sl", "m", "slosh lever x_cg - x_s", &C::Ubar_sl);
  v.mat("Gbar_sl", "1", "mode deflection at slosh station Y_k(x_sj)", &C::Gbar_sl);
  v.mat("G_sl", "1/s^2", "slosh-bending apparent gravity U_t Y_k'(x_sj)", &C::G_sl);
  v.vec("Gbar_bl", "1/s", "bending damping 2 zeta_b omega_b + aero", &C::Gbar_bl);
  v.vec("G_bl", "1/s^2", "bending stiffness omega_b^2 - aero", &C::G_bl);
  v.vec("B_bl", "m/s^2/rad", "control force on mode F_c Y_i(x_E)/T_i", &C::B_bl);
  v.vec("D_E", "m", "engine inertial coupling in bending", &C::D_E);
  v.vec("G_E", "m", "engine-rotation coupling in bending (0 in the resolved variant)", &C::G_E);
  v.vec("N_alpha", "m/s^2/rad", "aero force on mode q S_A C_Abl/T_i", &C::N_alpha);
  v.mat("Nbar_bl", "1", "slosh inertial coupling in bending m_s Y_i(x_s)/T_i", &C::Nbar_bl);
  v.mat("N_bl", "1/s^2", "slosh apparent gravity in bending U_t m_s Y_i'(x_s)/T_i", &C::N_bl);
  v.mat("N_eta", "1/s^2", "aero stiffness coupling between modes (k != i)", &C::N_eta);
  v.mat("N_etadot", "1/s", "aero damping coupling between modes (k != i)", &C::N_etadot);
  v.scalar("Nbar_E", "1/s", "engine damping 2 zeta_E omega_E", &C::Nbar_E);
  v.scalar("N_E", "1/s^2", "engine stiffness omega_E^2", &C::N_E);
  v.scalar("J_E", "1", "engine coupling to pitch acceleration", &C::J_E);
  v.scalar("L_E", "1/m", "engine coupling to drift acceleration m_E l_E/I_E", &C::L_E);
  v.scalar("P_E", "1/s^2", "engine pendulum U_t L_E", &C::P_E);
  v.vec("K_E", "1/m", "engine coupling to bending acceleration", &C::K_E);
  v.scalar("V", "m/s", "reference speed relative to the air", &C::V);
  v.scalar("q", "Pa", "dynamic pressure", &C::q);
  v.scalar("chi_c", "rad", "commanded pitch attitude from the launch vertical", &C::chi_c);
  v.scalar("altitude", "m", "altitude", &C::altitude);
  v.scalar("mach", "1", "Mach number", &C::mach);
  v.scalar("l_a", "m", "accelerometer lever x_cg - x_a", &C::l_a);
  v.vec("Y_a", "1", "mode deflection at the accelerometer", &C::Y_a);
  v.vec("Yp_a", "1/m", "mode slope at the accelerometer", &C::Yp_a);
  v.vec("Yp_G", "1/m", "mode slope at the position gyro", &C::Yp_G);
  v.vec("Yp_RG", "1/m", "mode slope at the rate gyro", &C::Yp_RG);
  v.scalar("Mp_alpha", "N m/rad", "bending moment per angle of attack", &C::Mp_alpha);
  v.scalar("Mp_beta", "N m/rad", "bending moment per gimbal angle", &C::Mp_beta);
  v.vec("Mp_eta", "kg m", "bending moment per modal acceleration", &C::Mp_eta);
  v.scalar("qS_m", "m/s^2", "q S_A/m (nonlinear aero)", &C::qS_m);
  v.scalar("qS_I", "1/(m s^2)", "q S_A/I (nonlinear aero)", &C::qS_I);
  v.scalar("x_cg", "m", "centre of gravity station", &C::x_cg);
  v.scalar("nI_E", "kg m^2", "n_E I_E (row scale of the gimbal equation)", &C::nI_E);
  v.scalar("m", "kg", "vehicle mass", &C::m);
  v.scalar("I", "kg m^2", "pitch moment of inertia about the CG", &C::I);
  v.vec("T", "kg", "bending generalized mass", &C::T);
  v.vec("m_s", "kg", "slosh mass", &C::m_s);
}

}  // namespace lvsim
