#pragma once
// The Launch Vehicle Data Program (seed Appendix C): from a vehicle description, every Section 2
// coefficient and both Appendix B cascade sets (free gimbal, gimbal held) at each time node.
#include <limits>
#include <string>
#include <vector>

#include "model/cascade.hpp"
#include "model/vehicle.hpp"

namespace lvsim {

// Checks of the mass-matrix form at one node (equations-notes §3 "Symmetry test").
struct NodeDiagnostics {
  double asymmetry = 0;      // max |S - S^T| / max |S|, S = D*M (resolved: rounding only)
  bool cholesky_ok = false;  // S positive definite (resolved variant)
  double det_M = 0, cond_M = 0;
  double cond_A_se_free = 0, cond_A_se_locked = 0;
};

struct DataProgramResult {
  Variant variant = Variant::Resolved;
  std::vector<PhysicalPoint> points;
  std::vector<Section2> coefficients;
  std::vector<CascadeCoefficients> cascade_free, cascade_locked;
  std::vector<NodeDiagnostics> diagnostics;
  std::vector<std::string> placeholders;  // inputs graded E or R
};

// Evaluates the description at t (tables, slosh, modes, aero integrals, bending moment).
PhysicalPoint evaluatePhysicalPoint(const VehicleDescription& v, double t);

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
// what failed (singular slosh pivot, mass matrix not positive definite in the resolved variant ...);
// with several failing nodes, the earliest.
DataProgramResult runDataProgram(const VehicleDescription& v, Variant variant, const DataProgramOptions& options = {});

// Aero integrals of a normal-force distribution dC_Nalpha/dx (piecewise linear on x) against mode
// shapes (exact Gauss quadrature for cubic Hermite shapes): fills C_Nbl, C_mbl, C_Abl, C_bl, C_dbl.
struct ModeShapeSet;
void aeroIntegrals(const std::vector<double>& x, const std::vector<double>& dCNdx, double x_cg,
                   const ModeShapeSet& modes, PhysicalPoint& p);

// Mode shapes on a station grid, cubic Hermite from values and slopes (exact for FE modes).
struct ModeShapeSet {
  std::vector<double> x;
  std::array<std::vector<double>, 3> Y, Yp;
  Vec3 omega_b = Vec3::Zero(), zeta_b = Vec3::Zero(), T = Vec3::Ones();
  double value(int i, double at) const;
  double slope(int i, double at) const;
};

}  // namespace lvsim
