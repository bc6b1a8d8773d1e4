#pragma once
// The Data Program's input: a vehicle and its reference trajectory, as tables versus flight time
// (and distributions along the body). Everything here is SI; io/ converts units on reading.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lvsim/model/coefficients.hpp"
#include "lvsim/model/provenance.hpp"
#include "lvsim/model/table.hpp"

namespace lvsim {

struct TimeTable {
  Table1D table;
  Provenance provenance;
  double operator()(double t) const { return table(t); }
};

// A cylindrical tank with a draining liquid column (liquid mass versus time).
struct Tank {
  std::string name;
  double radius = 0, bottom = 0, length = 0, density = 0;  // m, m (station of the bottom), m, kg/m^3
  TimeTable liquid_mass;                                   // kg
  double liquidHeight(double t) const;                     // m
};

// Slosh of one tank: given directly, or by the SP-106 cylinder model of a Tank.
struct SloshSpec {
  std::string name;
  enum class Model { Direct, Cylinder } model = Model::Direct;
  TimeTable m_s, x_s, omega_s;  // Direct
  int tank = -1;                // Cylinder: index into VehicleDescription::tanks
  TimeTable zeta_s;             // both
};

// Bending modes at one time node, given directly: values on a station grid (nose-normalised).
struct ModeSetNode {
  double t = 0;
  Vec3 omega_b = Vec3::Zero(), zeta_b = Vec3::Zero(), T = Vec3::Ones();
  std::array<std::vector<double>, 3> Y, Yp;  // on BendingSpec::stations
};

// A distribution along the body on a station grid (piecewise linear between stations).
struct Distribution {
  std::vector<double> x, value;
};

struct LumpedMassSpec {
  std::string name;
  double x = 0, mass = 0, inertia = 0;  // station (m), kg, pitch inertia about its own CG (kg m^2)
};

struct BendingSpec {
  enum class Model { Direct, Beam } model = Model::Direct;
  std::vector<double> stations;      // Direct: the grid of ModeSetNode Y/Yp
  std::vector<ModeSetNode> nodes;    // Direct: sorted by t
  Distribution mu_dry, EI;           // Beam: dry mass per length (kg/m), stiffness (N m^2)
  std::vector<LumpedMassSpec> lumped;  // Beam
  Vec3 zeta_b = Vec3::Constant(0.005);  // Beam: modal damping
  int elements = 100;                // Beam
  Provenance provenance;
};

struct AeroSpec {
  double S_A = 0;
  enum class Model { Point, Distribution } model = Model::Point;
  TimeTable C_Nalpha, x_cp;                  // Point: dC_Nalpha/dx = C_Nalpha delta(x - x_cp)
  std::vector<double> dist_t, dist_x;        // Distribution: rows at dist_t, columns at dist_x
  std::vector<std::vector<double>> dCNdx;    // 1/(rad m)
  Provenance provenance;
};

struct BendingMomentSpec {
  double station = 0;
  enum class Model { Direct, Computed } model = Model::Computed;
  TimeTable Mp_alpha, Mp_beta;
  std::array<TimeTable, 3> Mp_eta;
};

struct EngineSpec {
  int n_E = 4;
  double m_E = 0, l_E = 0, I_E = 0, x_E = 0, zeta_E = 0, omega_E = 0;
  Provenance provenance;
};

struct VehicleDescription {
  std::string name, source_file;
  std::vector<double> nodes;  // Data Program output times (s), strictly increasing
  TimeTable F, F_c, D, m, I, x_cg, q, V, mach, altitude, chi_c;
  EngineSpec engines;
  std::vector<Tank> tanks;
  std::array<SloshSpec, 3> slosh;
  BendingSpec bending;
  AeroSpec aero;
  double x_a = 0, x_G = 0, x_RG = 0;
  BendingMomentSpec bending_moment;
};

}  // namespace lvsim
