#include "cli/run_setup.hpp"

#include "io/coefficient_file.hpp"
#include "io/errors.hpp"
#include "io/vehicle_toml.hpp"

namespace lvsim {

namespace {

// The reference trajectory the wind angle is evaluated along: the vehicle's tables at all its nodes
// (the values the Data Program reports there), whichever nodes the run's coefficients cover.
ReferenceTrajectory trajectoryOf(const VehicleDescription& v) {
  std::vector<double> h, V, M, q, chi;
  for (double t : v.nodes)
    h.push_back(v.altitude(t)), V.push_back(v.V(t)), M.push_back(v.mach(t)), q.push_back(v.q(t)), chi.push_back(v.chi_c(t));
  return ReferenceTrajectory::fromColumns(v.nodes, h, V, M, q, chi);
}

Table1D windAngle(const RunCase& c, const VehicleDescription& v, std::string& description) {
  if (c.wind.kind == "none") {
    description = "calm";
    return Table1D({v.nodes.front()}, {0.0});
  }
  const ReferenceTrajectory traj = trajectoryOf(v);
  const WindSetup setup = buildWindSetup(c.wind, &traj);
  description = setup.description;
  const WindExcitation ex = makeWindExcitation(c.wind, setup, traj);
  // alpha_w at the Data Program nodes (V, chi_c and altitude are linear between them) plus every
  // profile breakpoint crossed (alphaWTable adds them): knots that are breakpoints anyway.
  return ex.alphaWTable(v.nodes);
}

}  // namespace

RunSetup buildRun(const RunCase& c, int threads) {
  RunSetup s;
  s.run_case = c;
  const std::string& vehicle_file = c.vehicle;  // readRunCase resolved it against the case file
  s.input_files = {c.file, vehicle_file};
  const VehicleDescription v = readVehicleToml(vehicle_file);
  RunCoefficients rc = runCoefficients(c, v, threads);
  s.data = std::move(rc.data);
  s.coefficient_file = rc.file, s.coefficient_hash = rc.content_hash;
  std::vector<double> times;
  for (const Section2& sc : s.data.coefficients) times.push_back(sc.t);
  CoefficientTable table(times, s.data.coefficients, c.interp);
  ClosedLoopOptions opt = c.options;
  opt.accel = AccelMethod::LU;
  if (c.solver == SolverKind::Rkg) {
    opt.accel = c.rkg_coefficients == RkgCoefficients::Exact ? AccelMethod::CascadeExact : AccelMethod::CascadeTables;
    if (c.rkg_coefficients == RkgCoefficients::Tables) table.setCascadeTables(s.data.cascade_free, s.data.cascade_locked);
  }
  Table1D alpha_w;
  try {
    alpha_w = windAngle(c, v, s.wind_description);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(c.file, "wind", 0, e.what());
  }
  StopConfig stop = c.stop;
  if (c.solver == SolverKind::Rkg && c.rkg.rule == StopRule::clamp1967) stop.rule = StopEquations::Clamp1967;
  try {
    s.model = std::make_unique<ClosedLoopVehicle>(table, c.control, stop, c.aero, alpha_w, opt);
  } catch (const std::invalid_argument& e) {
    throw InputError(c.file, "", 0, e.what());
  }
  const std::vector<std::string> names = s.model->stateNames();
  s.y0 = Eigen::VectorXd::Zero(s.model->size());
  for (const auto& [name, value] : c.initial.values) {
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(c.file, "initial." + name, 0, "no such state in this configuration");
    s.y0(it - names.begin()) = value;
  }
  if (c.stop.enabled && std::abs(s.y0(kBeta)) > c.stop.beta_max)
    throw InputError(c.file, "initial.beta", 0, "initial gimbal angle beyond the stop");
  return s;
}

}  // namespace lvsim
