#include "lvsim/sim/problem.hpp"

#include <algorithm>
#include <cmath>

namespace lvsim {

ReferenceTrajectory trajectoryOf(const DataProgramResult& r) {
  const TrajectoryColumns& c = r.trajectory;
  return ReferenceTrajectory::fromColumns(c.t, c.altitude, c.V, c.mach, c.q, c.chi_c);
}

namespace {

// alpha_w at the Data Program nodes (V, chi_c and altitude are linear between them): knots that
// are breakpoints anyway.
Table1D windAngle(const WindAngleSource& wind, const DataProgramResult& r, std::string& description) {
  if (!wind) {
    description = "calm";
    return Table1D({r.coefficients.front().t}, {0.0});
  }
  std::vector<double> times;
  for (const Section2& c : r.coefficients) times.push_back(c.t);
  return wind(trajectoryOf(r), times, description);
}

ClosedLoopOptions modelOptions(const SimCase& c) {
  ClosedLoopOptions opt = c.options;
  opt.accel = AccelMethod::LU;
  if (c.solver == SolverKind::Rkg)
    opt.accel = c.rkg_coefficients == RkgCoefficients::Exact ? AccelMethod::CascadeExact : AccelMethod::CascadeTables;
  return opt;
}

}  // namespace

Problem buildProblem(const SimCase& c, const VehicleDescription& vehicle, const WindAngleSource& wind) {
  DataProgramResult data;
  try {
    data = runDataProgram(vehicle, c.variant);
  } catch (const std::domain_error& e) {
    throw CaseError(true, "", e.what());
  }
  return buildProblem(c, std::move(data), wind);
}

Problem buildProblem(const SimCase& c, DataProgramResult data, const WindAngleSource& wind) {
  Problem p;
  p.data = std::move(data);
  if (!p.data.cascade_error.empty() && c.solver == SolverKind::Rkg)
    throw CaseError(true, "", p.data.cascade_error + " (the RKG path needs the cascade)");
  std::vector<double> times;
  for (const Section2& sc : p.data.coefficients) times.push_back(sc.t);
  CoefficientTable table(times, p.data.coefficients, c.interp);
  const ClosedLoopOptions opt = modelOptions(c);
  if (opt.accel == AccelMethod::CascadeTables) table.setCascadeTables(p.data.cascade_free, p.data.cascade_locked);
  const Table1D alpha_w = windAngle(wind, p.data, p.wind_description);
  try {
    p.model = std::make_unique<ClosedLoopVehicle>(table, c.control, c.stop, c.aero, alpha_w, opt);
  } catch (const std::invalid_argument& e) {
    throw CaseError(false, "", e.what());
  }
  const std::vector<std::string> names = p.model->stateNames();
  p.y0 = Eigen::VectorXd::Zero(p.model->size());
  for (const auto& [name, value] : c.initial.values) {
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string valid;
      for (const std::string& n : names) valid += (valid.empty() ? "" : " ") + n;
      throw CaseError(false, "initial." + name, "no such state in this configuration (states: " + valid + ")");
    }
    p.y0(it - names.begin()) = value;
  }
  if (c.stop.enabled && std::abs(p.y0(kBeta)) > c.stop.beta_max)
    throw CaseError(false, "initial.beta", "initial gimbal angle beyond the stop");
  p.t0 = c.t0;
  p.t_final = c.t_final;
  return p;
}

}  // namespace lvsim
