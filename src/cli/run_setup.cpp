#include "cli/run_setup.hpp"

#include <iostream>

#include "cli/provenance.hpp"
#include "io/errors.hpp"
#include "io/vehicle_toml.hpp"
#include "model/format.hpp"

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

Table1D windAngle(const RunCase& c, const DataProgramResult& r, RunSetup& s) {
  if (c.wind.kind == "none") {
    s.wind_description = "calm";
    return Table1D({r.points.front().t}, {0.0});
  }
  const ReferenceTrajectory traj = trajectoryOf(r);
  const WindSetup setup = buildWindSetup(c.wind, &traj);
  s.wind_description = setup.description;
  s.wind_t_ref = setup.t_ref, s.wind_h_ref = setup.h_ref;
  if (setup.placeholder) s.placeholders.push_back("wind profile " + c.wind.profile_file + " [placeholder]");
  const WindExcitation ex = makeWindExcitation(c.wind, setup, traj);
  // alpha_w at the Data Program nodes (V, chi_c and altitude are linear between them) plus every
  // profile breakpoint crossed (alphaWTable adds them): knots that are breakpoints anyway.
  std::vector<double> times;
  for (const PhysicalPoint& p : r.points) times.push_back(p.t);
  return ex.alphaWTable(times);
}

// The RKG `tables` mode interpolates the cascade sets between nodes; where the slosh-station
// matrix A_se is ill-conditioned between nodes, the interpolated K's are far from the exact
// ones (and a run can diverge). Checked at each interval's midpoint, both gimbal modes.
constexpr double kTablesCondWarn = 1e6;

void warnTablesConditioning(const CoefficientTable& table, const std::string& vehicle_file) {
  const std::vector<double>& t = table.breakpoints();
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    Section2 mid;
    table.evaluate(0.5 * (t[i] + t[i + 1]), mid);
    for (bool locked : {false, true}) {
      std::string cond;
      try {
        const double k = computeCascade(mid, locked).cond_A_se;
        if (k > kTablesCondWarn) cond = formatNumber(k, 3);
      } catch (const std::domain_error&) {
        cond = "singular";
      }
      if (!cond.empty())
        std::cerr << "lvsim run: warning: " << vehicle_file << ": cond(A_se) = " << cond << " at t = "
                  << formatNumber(mid.t, 8) << " s (gimbal " << (locked ? "held" : "free")
                  << "), between nodes: solver.coefficients = \"tables\" is inaccurate there\n";
    }
  }
}

}  // namespace

DataProgramResult runCaseDataProgram(const RunCase& c) {
  const VehicleDescription v = readVehicleToml(c.vehicle);  // readRunCase resolved it against the case file
  if (c.t0 < v.nodes.front() || c.t_final > v.nodes.back())  // no silent end-hold of the tables
    throw InputError(c.file, c.t0 < v.nodes.front() ? "t0" : "t_final", 0,
                     "[" + formatNumber(c.t0, 10) + ", " + formatNumber(c.t_final, 10) + "] s leaves the vehicle's time nodes [" +
                         formatNumber(v.nodes.front(), 10) + ", " + formatNumber(v.nodes.back(), 10) + "] s (" + c.vehicle + ")");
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
  const std::string& vehicle_file = c.vehicle;
  s.input_files = {c.file, vehicle_file};
  for (const std::string& f : vehicleTableFiles(vehicle_file)) s.input_files.push_back(f);
  if (c.wind.kind != "none") s.input_files.push_back(c.wind.profile_file);
  if (!c.aero_table.empty()) s.input_files.push_back(c.aero_table);
  s.data = data;
  if (!s.data.cascade_error.empty()) {
    if (c.solver == SolverKind::Rkg)
      throw InputError(vehicle_file, "", 0, s.data.cascade_error + " (the RKG path needs the cascade)");
    std::cerr << "lvsim run: warning: " << vehicle_file << ": " << s.data.cascade_error
              << " (not used: CVODE runs the LU path)\n";
  }
  for (const std::string& p : s.data.placeholders) s.placeholders.push_back("vehicle " + p);
  std::vector<double> times;
  for (const Section2& sc : s.data.coefficients) times.push_back(sc.t);
  CoefficientTable table(times, s.data.coefficients, c.interp);
  ClosedLoopOptions opt = c.options;
  opt.accel = AccelMethod::LU;
  if (c.solver == SolverKind::Rkg) {
    opt.accel = c.rkg_coefficients == RkgCoefficients::Exact ? AccelMethod::CascadeExact : AccelMethod::CascadeTables;
    if (c.rkg_coefficients == RkgCoefficients::Tables) {
      table.setCascadeTables(s.data.cascade_free, s.data.cascade_locked);
      warnTablesConditioning(table, vehicle_file);
    }
  }
  Table1D alpha_w;
  try {
    alpha_w = windAngle(c, s.data, s);
  } catch (const InputError& e) {  // the profile file's own error, located in the case as well
    throw InputError(c.file, "wind.profile", 0, e.what());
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
    if (it == names.end()) {
      std::string valid;
      for (const std::string& n : names) valid += (valid.empty() ? "" : " ") + n;
      throw InputError(c.file, "initial." + name, 0, "no such state in this configuration (states: " + valid + ")");
    }
    s.y0(it - names.begin()) = value;
  }
  if (c.stop.enabled && std::abs(s.y0(kBeta)) > c.stop.beta_max)
    throw InputError(c.file, "initial.beta", 0, "initial gimbal angle beyond the stop");
  return s;
}

}  // namespace lvsim
