#pragma once
// The Launch Vehicle Data Program (seed Appendix C): from a vehicle description, every Section 2
// coefficient and both Appendix B cascade sets (free gimbal, gimbal held) at each time node.
#include <array>
#include <string>
#include <vector>

#include "lvsim/model/cascade.hpp"
#include "lvsim/model/vehicle.hpp"

namespace lvsim {

// Checks of the mass-matrix form at one node (equations-notes §3 "Symmetry test").
struct NodeDiagnostics {
  double asymmetry = 0;      // max |S - S^T| / max |S|, S = D*M (resolved: rounding only)
  bool cholesky_ok = false;  // S positive definite (resolved variant)
  double det_M = 0, cond_M = 0;
  double cond_A_se_free = 0, cond_A_se_locked = 0;
};

// Mode shapes on a station grid, cubic Hermite from values and slopes (exact for FE modes).
struct ModeShapeSet {
  std::vector<double> x;
  std::array<std::vector<double>, 3> Y, Yp;
  Vec3 omega_b = Vec3::Zero(), zeta_b = Vec3::Zero(), T = Vec3::Ones();
  double value(int i, double at) const;
  double slope(int i, double at) const;
};

struct DataProgramResult {
  Variant variant = Variant::Resolved;
  std::vector<PhysicalPoint> points;
  std::vector<Section2> coefficients;
  std::vector<CascadeCoefficients> cascade_free, cascade_locked;
  std::vector<NodeDiagnostics> diagnostics;
  std::vector<std::string> placeholders;  // inputs graded E or R
  std::vector<ModeShapeSet> modes;        // the bending mode shapes at each node
  // The first node's cascade failure (A_se or Q singular, a non-finite K); empty if none. Those
  // nodes hold zero cascade sets with cond_A_se = inf: `lvsim data` and the RKG path reject the
  // result, the LU path (CVODE) does not use the cascade.
  std::string cascade_error;
};

// Evaluates the description at t (tables, slosh, modes, aero integrals, bending moment); the mode
// shapes used go to *modes when given.
PhysicalPoint evaluatePhysicalPoint(const VehicleDescription& v, double t, ModeShapeSet* modes = nullptr);

// Runs the Data Program at every node. Throws std::domain_error naming the time and what failed
// (mass matrix not positive definite in the resolved variant, a non-finite coefficient ...); a
// cascade failure is reported in cascade_error instead.
DataProgramResult runDataProgram(const VehicleDescription& v, Variant variant);

// Aero integrals of a normal-force distribution dC_Nalpha/dx (piecewise linear on x) against mode
// shapes (exact Gauss quadrature for cubic Hermite shapes): fills C_Nbl, C_mbl, C_Abl, C_bl, C_dbl.
void aeroIntegrals(const std::vector<double>& x, const std::vector<double>& dCNdx, double x_cg,
                   const ModeShapeSet& modes, PhysicalPoint& p);

}  // namespace lvsim
