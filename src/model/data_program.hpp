#pragma once
// The Launch Vehicle Data Program (seed Appendix C): from a vehicle description, every Section 2
// coefficient and both Appendix B cascade sets (free gimbal, gimbal held) at each time node.
#include <array>
#include <limits>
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

// The vehicle's reference trajectory at its nodes, as columns (PhysicalPoint's q, V, mach,
// altitude, chi_c).
struct TrajectoryColumns {
  std::vector<double> t, altitude, V, mach, q, chi_c;
};

struct DataProgramResult {
  Variant variant = Variant::Resolved;
  // At every node of the vehicle, also when the rest covers a window of them: the trajectory a
  // wind's trigger (max q, a Mach crossing) is searched along must not depend on the run's span.
  TrajectoryColumns trajectory;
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
  // The content hash of the inputs when the result was read from a coefficient file (io sets it;
  // "" when computed here).
  std::string content_hash;
};

// Evaluates the description at t (tables, slosh, modes, aero integrals, bending moment); the mode
// shapes used go to *modes when given.
PhysicalPoint evaluatePhysicalPoint(const VehicleDescription& v, double t, ModeShapeSet* modes = nullptr);

// The beam model at t: the structure plus the liquid columns (bending.model = "beam").
struct BeamModel;
BeamModel beamModelAt(const VehicleDescription& v, double t);

struct DataProgramOptions {
  // Only the nodes covering [t_begin, t_end] (the last node at or before t_begin to the first at or
  // after t_end); the default window takes every node.
  double t_begin = -std::numeric_limits<double>::infinity();
  double t_end = std::numeric_limits<double>::infinity();
  int threads = 1;  // nodes computed in parallel; <= 0: defaultThreadCount(). Output identical for any count.
};

// The machine's hardware threads (at least 1).
int defaultThreadCount();

// Runs the Data Program at the nodes of the window. Throws std::domain_error naming the time and
// what failed (mass matrix not positive definite in the resolved variant, a non-finite coefficient
// ...; with several failing nodes, the earliest); a cascade failure is reported in cascade_error
// instead (the earliest node's).
DataProgramResult runDataProgram(const VehicleDescription& v, Variant variant, const DataProgramOptions& options = {});

// Aero integrals of a normal-force distribution dC_Nalpha/dx (piecewise linear on x) against mode
// shapes (exact Gauss quadrature for cubic Hermite shapes): fills C_Nbl, C_mbl, C_Abl, C_bl, C_dbl.
void aeroIntegrals(const std::vector<double>& x, const std::vector<double>& dCNdx, double x_cg,
                   const ModeShapeSet& modes, PhysicalPoint& p);

}  // namespace lvsim
