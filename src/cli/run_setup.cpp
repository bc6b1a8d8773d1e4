#include "cli/run_setup.hpp"

#include "io/errors.hpp"
#include "io/vehicle_toml.hpp"

namespace lvsim {

namespace {

// The reference trajectory the wind angle is evaluated along: the Data Program's nodes.
ReferenceTrajectory trajectoryOf(const DataProgramResult& r) {
  std::vector<double> t, h, V, M, q, chi;
  for (const PhysicalPoint& p : r.points) {
    t.push_back(p.t), h.push_back(p.altitude), V.push_back(p.V), M.push_back(p.mach), q.push_back(p.q);
    chi.push_back(p.chi_c);
  }
  return ReferenceTrajectory::fromColumns(t, h, V, M, q, chi);
}

Table1D windAngle(const RunCase& c, const DataProgramResult& r, std::string& description) {
  if (c.wind.kind == "none") {
    description = "calm";
    return Table1D({r.points.front().t}, {0.0});
  }
  const ReferenceTrajectory traj = trajectoryOf(r);
  const WindSetup setup = buildWindSetup(c.wind, &traj);
  description = setup.description;
  const WindExcitation ex = makeWindExcitation(c.wind, setup, traj);
  // alpha_w at the Data Program nodes (V, chi_c and altitude are linear between them) plus every
  // profile breakpoint crossed (alphaWTable adds them): knots that are breakpoints anyway.
  std::vector<double> times;
  for (const PhysicalPoint& p : r.points) times.push_back(p.t);
  return ex.alphaWTable(times);
}

}  // namespace

DataProgramResult runCaseDataProgram(const RunCase& c) {
  const VehicleDescription v = readVehicleToml(c.vehicle);  // readRunCase resolved it against the case file
  try {
    return runDataProgram(v, c.variant);
  } catch (const std::domain_error& e) {
    throw InputError(c.vehicle, "", 0, e.what());
  }
}

RunSetup buildRun(const RunCase& c) { return buildRun(c, runCaseDataProgram(c)); }

RunSetup buildRun(const RunCase& c, const DataProgramResult& data) {
  RunSetup s;
  s.run_case = c;
  s.input_files = {c.file, c.vehicle};
  s.data = data;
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
    alpha_w = windAngle(c, s.data, s.wind_description);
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
