#pragma once
// Free-free Euler-Bernoulli beam bending modes by finite elements (2-node Hermite cubics).
// Stations x are measured forward from the engine gimbal plane; the nose is x.back().
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

namespace lvsim {

struct LumpedMass {
  double x = 0;  // station (m), inside [x.front(), x.back()]
  double m = 0;  // mass (kg), > 0
  double I = 0;  // pitch inertia about its own CG (kg m^2), >= 0
};

// Distributed description: mu (kg/m) and EI (N m^2) given at stations x, linear in between.
struct BeamModel {
  std::vector<double> x, mu, EI;
  std::vector<LumpedMass> lumped;
};

// Rigid-body properties of the same model (beam plus lumped masses).
struct RigidProperties {
  double m = 0;     // total mass (kg)
  double x_cg = 0;  // centre of gravity station (m)
  double I = 0;     // pitch inertia about x_cg (kg m^2)
};

// Assembled global matrices; DOF 2k is deflection, 2k+1 slope, at node k (station nodes[k]).
struct BeamMatrices {
  std::vector<double> nodes;  // nElements + 1 stations spanning [x.front(), x.back()], see assembleBeam
  Eigen::SparseMatrix<double> K, M;  // stiffness (from EI), consistent mass (mu plus lumped masses); banded
};

struct BeamModes {
  // Mode index i is 0-based: i = 0 is the seed's mode 1.
  std::vector<double> omega_b;           // elastic natural frequencies (rad/s), ascending
  std::vector<double> T;                 // generalized masses phi_i^T M phi_i (kg), with Y_i(x_nose) = 1
  std::array<double, 2> omega2_rigid{};  // discarded rigid-body eigenvalues (rad^2/s^2), ~0
  double m = 0, x_cg = 0, I = 0;         // rigid properties, as rigidProperties()
  std::vector<double> nodes;             // mesh nodes
  Eigen::MatrixXd phi;                   // (2 * nodes.size()) x nModes nodal mode vectors

  int nModes() const { return static_cast<int>(omega_b.size()); }
  double Y(int i, double x) const;   // mode deflection (-), Y_i(nodes.back()) = 1
  double Yp(int i, double x) const;  // mode slope dY_i/dx (1/m)
};

// Throws std::invalid_argument naming the problem: < 2 stations, sizes differ, stations not strictly
// increasing, non-finite data, mu <= 0 or EI <= 0 at a station, lumped mass <= 0, inertia < 0, or a
// lumped mass outside the span.
void validateBeamModel(const BeamModel& model);

// Exact for piecewise-linear mu.
RigidProperties rigidProperties(const BeamModel& model);

// nElements elements, equal-length between the span ends and the lumped-mass stations (each such
// station is a node; elements go to the segments in proportion to length, at least one each: the
// mesh is uniform without interior lumped masses). mu and EI are integrated exactly (Gauss-Legendre
// on each piece between stations); a lumped mass adds m to its deflection and I to its slope DOF.
// Throws std::invalid_argument for bad input or fewer elements than segments.
BeamMatrices assembleBeam(const BeamModel& model, int nElements);

// First nModes elastic modes, normalised to unit nose deflection: the nModes + 2 lowest eigenpairs of
// K v = lambda M v by shift-invert Lanczos (Spectra) with a long-double banded Cholesky factor,
// accurate to ~1e-13 relative (tests/test_beam.cpp compares a long-double dense eigendecomposition). Throws std::invalid_argument for bad
// input or nModes < 1 or too few elements (2 * (nElements + 1) DOFs must hold 2 rigid + nModes modes),
// std::runtime_error if the eigensolver fails, the two lowest eigenvalues are not rigid-body (~0), or
// a mode has no nose deflection to normalise by.
BeamModes computeBeamModes(const BeamModel& model, int nModes = 3, int nElements = 100);

}  // namespace lvsim
