#pragma once
// The nine mechanical degrees of freedom of the pitch-plane model, in the seed's order (B.1).
#include <Eigen/Dense>

namespace lvsim {

inline constexpr int kModes = 3;  // bending modes eta_1..3
inline constexpr int kTanks = 3;  // slosh tanks Ys_1..3 (1 S-IC fuel, 2 S-IC LOX, 3 S-II LOX)
inline constexpr int kDof = 9;

// Generalised coordinates q = (beta, Y, phi, eta_1..3, Ys_1..3).
enum Dof : int { kBeta = 0, kY = 1, kPhi = 2, kEta = 3, kYs = 6 };

using Vec9 = Eigen::Matrix<double, kDof, 1>;
using Mat9 = Eigen::Matrix<double, kDof, kDof>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Gimbal stop mode (kept outside the state vector): free, or held on the +/- stop.
enum class GimbalMode : int { Free = 0, StuckPos = 1, StuckNeg = -1 };
inline int stopSide(GimbalMode m) { return static_cast<int>(m); }

// Model variant (equations-notes "Defaults to implement", item 2).
enum class Variant { Resolved, Literal1967 };

}  // namespace lvsim
