#pragma once
// The implicit Section 2 equations as a mass-matrix system M(t) q'' = f(t, q, q', beta_A, alpha)
// (equations-notes §3), for the free gimbal and for the gimbal held on its stop.
#include "lvsim/model/coefficients.hpp"

namespace lvsim {

// Rigid-body aerodynamic contributions to f_Y and f_phi (linear: A_t alpha and -A_r alpha; the
// nonlinear option replaces them by table look-ups above the switch angle).
struct RigidAero {
  double Y = 0, phi = 0;
};
RigidAero linearRigidAero(const Section2& c, double alpha);

// Angle of attack (B.4): alpha = phi - Y'/V + alpha_w, with V floored at v_floor (> 0) so the
// liftoff point V = 0 stays finite (there q = 0 and every alpha term carries q).
double angleOfAttack(const Section2& c, const Vec9& q, const Vec9& qd, double alpha_w, double v_floor);

struct MassSystem {
  Mat9 M;
  Vec9 f;
};

// Assembles M and f. In a stuck mode the beta row becomes beta'' = 0, the engine columns leave the
// other rows and beta enters the forcing at s * beta_max (locked 8-DOF system, notes §5).
MassSystem assembleMassSystem(const Section2& c, const Vec9& q, const Vec9& qd, double beta_A,
                              double alpha, const RigidAero& aero, GimbalMode mode, double beta_max);
// The two halves of assembleMassSystem (the same entries). M depends on the coefficients and on
// whether the gimbal is held only, not on the state: a caller evaluating many states at one time
// (Newton iterations, the Jacobian's columns) factors it once.
Mat9 assembleMassMatrix(const Section2& c, GimbalMode mode);
Vec9 assembleForcing(const Section2& c, const Vec9& q, const Vec9& qd, double beta_A, double alpha,
                     const RigidAero& aero, GimbalMode mode, double beta_max);

// Accelerations q'' by an LU solve of the assembled system.
Vec9 solveAccelerations(const MassSystem& sys);

// D*M with D = diag(n_E I_E, m, I, T_i, m_sj): the kinetic-energy matrix in the resolved variant.
Mat9 scaledMassMatrix(const Section2& c, const Mat9& M);

// Instrument signals (Section 2): accelerometer y''(x_a), position gyro phi_i, rate gyro r_i
// (the seed's theta_i, notes E7), and the bending moment at the chosen station.
struct Sensors {
  double accel = 0, phi_i = 0, rate = 0, bending_moment = 0;
};
Sensors sensorSignals(const Section2& c, const Vec9& q, const Vec9& qd, const Vec9& qdd, double alpha);

// Momentum-consistent plastic impact on the stop (notes §5): q'+ = q'- - (beta'-/g_beta) g with
// g = M^-1 e_beta of the free system. Zeroes beta' and keeps every (MM q')_k, k != beta.
Vec9 momentumImpact(const Mat9& M_free, const Vec9& qd);

}  // namespace lvsim
