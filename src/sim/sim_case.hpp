#pragma once
// The simulation settings of a case, independent of any file format: the model's configuration,
// the initial state, the span, the integrator choice with every integrator's options, and the
// output/event settings. io reads a case file into it (io/run_case.hpp adds the file names and
// the wind input); sim builds and runs the problem from it.
#include <map>
#include <string>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/model/divergence.hpp"
#include "lvsim/model/dof.hpp"
#include "lvsim/solvers/arkode_integrator.hpp"
#include "lvsim/solvers/cvode_integrator.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/rkg.hpp"

namespace lvsim {

enum class SolverKind { Cvode, Arkode, Rkg };
enum class RkgCoefficients { Exact, Tables };  // notes default 10: recompute or interpolate K sets

struct InitialState {
  std::map<std::string, double> values;  // state name (ClosedLoopVehicle::stateNames) -> value, SI
};

struct SimCase {
  Variant variant = Variant::Resolved;
  Interp interp = Interp::Linear;   // coefficient interpolation in time
  double t0 = 0, t_final = 0;       // s
  // The Data Program's tables from this file of `lvsim data` ("" = computed from the vehicle); io
  // reads and checks it (io/coefficient_file.hpp), the simulation gets the tables either way.
  std::string coefficient_file;

  ControlConfig control;            // option, F_N, filter constants, gain schedule, z_I, E8 form
  StopConfig stop;                  // beta_max, impact law, release hysteresis, enabled
  AeroConfig aero;                  // nonlinear option (table), v_floor
  ClosedLoopOptions options;        // acceleration method is set from the solver choice
  InitialState initial;             // names checked by buildProblem

  SolverKind solver = SolverKind::Cvode;
  CvodeOptions cvode;
  ArkodeOptions arkode;
  RkgOptions rkg;
  RkgCoefficients rkg_coefficients = RkgCoefficients::Exact;
  DriverOptions driver;             // dt_out, sample_steps, chatter guard (t0/t_final copied in)
  double eigen_dt = 0;              // > 0: Jacobian eigenvalues every eigen_dt seconds in /diagnostics
  double state_bound = kDefaultStateBound;  // |state| beyond this (SI) ends the run failed (model/divergence.hpp)
};

// The gimbal-stop rule is one choice read by two layers, the model's equations (stop.rule) and
// RKG's step-boundary handling (rkg.rule): set here, so the two copies cannot disagree.
inline void setStopRule(SimCase& c, StopRule rule) { c.stop.rule = c.rkg.rule = rule; }

// The integrator's name as the factory knows it and the run file records it: "cvode-bdf",
// "cvode-adams", "arkode:TABLE" or "rkg".
std::string integratorName(const SimCase& c);

}  // namespace lvsim
