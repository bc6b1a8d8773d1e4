#pragma once
// The 1967 explicit cascade (Appendix B, B.5-B.36): the K, C and Q coefficients from their closed
// forms (equations-notes §4), free and held on the stop, and the cascade evaluation itself.
#include <array>

#include "lvsim/model/mass_matrix.hpp"

namespace lvsim {

struct CascadeCoefficients {
  std::array<double, 164> K{};  // K[67..163] used (K74..K85 unused, notes E25); others zero
  Mat3 C = Mat3::Zero();        // C(j, i) = C_ji: slosh row j, mode i (B.30)
  std::array<double, 10> Q{};   // Q[1..9], column-major as B.29
  double cond_A_se = 0;         // 2-norm condition number of the slosh-station pivot matrix
  bool locked = false;          // gimbal held on its stop (second K set)
};

// Throws std::domain_error when the pivot A_se or the final 3x3 solve is singular. Without
// check_conditioning the two 3x3 SVDs are skipped (cond_A_se stays 0: not computed): for callers
// that checked the conditioning where it matters already (the exact RKG path checks its table's
// nodes and midpoints once, ClosedLoopVehicle); the same K, C and Q bit for bit.
CascadeCoefficients computeCascade(const Section2& c, bool locked, bool check_conditioning = true);
// The same into `out`: every member but the unused K entries (cascadeKUsed), which are left as
// they are (zero in a set that only this, the table interpolation or a default construction wrote).
// The exact RKG path keeps one set per gimbal state and recomputes it at every new time, and a
// returned set cost a zero-filled temporary and its copy (about 370 of 1 900 instructions per set).
void computeCascade(const Section2& c, bool locked, CascadeCoefficients& out, bool check_conditioning = true);

// Accelerations q'' by the cascade B.5-B.33 (no linear solve). mode selects the beta terms (a
// stuck mode needs a locked coefficient set: beta at s*beta_max, beta'' = 0).
Vec9 cascadeAccelerations(const CascadeCoefficients& k, const Section2& c, const Vec9& q, const Vec9& qd,
                          double beta_A, double alpha, const RigidAero& aero, GimbalMode mode,
                          double beta_max);

// Instruments by B.34-B.36 from the K coefficients.
Sensors cascadeSensors(const CascadeCoefficients& k, const Section2& c, const Vec9& q, const Vec9& qd,
                       const Vec9& qdd, double alpha);

// Name and unit of K[n] for tables and listings ("" for the unused indices).
const char* cascadeKUnits(int n);
bool cascadeKUsed(int n);

}  // namespace lvsim
