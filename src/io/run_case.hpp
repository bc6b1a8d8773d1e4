#pragma once
// A simulation case (`lvsim run CASE.toml`): one config struct, read from TOML by readRunCase and
// written back into every output file by runCaseAttributes (Drake's one struct, one serializer).
#include <map>
#include <string>
#include <vector>

#include "io/wind_io.hpp"
#include "model/closed_loop.hpp"
#include "solvers/cvode_integrator.hpp"
#include "solvers/hybrid_driver.hpp"
#include "solvers/rkg.hpp"

namespace lvsim {

enum class SolverKind { Cvode, Rkg };
enum class RkgCoefficients { Exact, Tables };  // notes default 10: recompute or interpolate K sets

struct InitialState {
  std::map<std::string, double> values;  // state name (ClosedLoopVehicle::stateNames) -> value, SI
};

struct RunCase {
  std::string file;                 // the case file itself
  std::string vehicle;              // vehicle TOML, resolved against the case file's directory
  std::string coefficients;         // coefficient file of `lvsim data`, resolved ("" = Data Program in memory)
  Variant variant = Variant::Resolved;
  Interp interp = Interp::Linear;   // coefficient interpolation in time
  double t0 = 0, t_final = 0;       // s; t_final <= 0: the last vehicle node

  ControlConfig control;            // option, F_N, filter constants, gain schedule, z_I, E8 form
  StopConfig stop;                  // beta_max, impact law, release hysteresis, enabled
  AeroConfig aero;                  // nonlinear option (table from aero_table CSV), v_floor
  std::string aero_table;           // C_N(t, alpha), x_cp(t, alpha) CSV, resolved ("" = none)
  WindCase wind;                    // kind "none" = calm
  ClosedLoopOptions options;        // acceleration method is set from the solver choice
  InitialState initial;            // names not checked here: the run command validates them

  SolverKind solver = SolverKind::Cvode;
  CvodeOptions cvode;
  RkgOptions rkg;
  RkgCoefficients rkg_coefficients = RkgCoefficients::Exact;
  DriverOptions driver;             // dt_out, sample_steps, chatter guard (t0/t_final copied in)
  double eigen_dt = 0;              // > 0: Jacobian eigenvalues every eigen_dt seconds in /diagnostics
};

// Throws InputError (file:line: key: what) on any malformed, missing, unknown or inconsistent key.
// Format: docs/case-format.md.
RunCase readRunCase(const std::string& file);

// Every resolved setting as flat "section.key" -> text, for the /config group of output files.
std::map<std::string, std::string> runCaseAttributes(const RunCase& c);

}  // namespace lvsim
