#include "lvsim/io/run_setup.hpp"

#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/run_output.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

// The RKG `tables` mode interpolates the cascade sets between nodes; where the slosh-station
// matrix A_se is ill-conditioned between nodes, the interpolated K's are far from the exact
// ones (and a run can diverge). Checked at each interval's midpoint, both gimbal modes.
constexpr double kTablesCondWarn = 1e6;

void warnTablesConditioning(const DataProgramResult& data, Interp interp, const std::string& vehicle_file,
                            std::vector<std::string>& warnings) {
  std::vector<double> t;
  for (const Section2& sc : data.coefficients) t.push_back(sc.t);
  for (const CascadeCheckPoint& p : cascadeConditioning(CoefficientTable(t, data.coefficients, interp))) {
    if (!p.midpoint) continue;  // the nodes: the Data Program's own check
    const std::string cond = !p.error.empty() ? "singular" : p.cond_A_se > kTablesCondWarn ? formatNumber(p.cond_A_se, 3) : "";
    if (!cond.empty())
      warnings.push_back(vehicle_file + ": cond(A_se) = " + cond + " at t = " + formatNumber(p.t, 8) +
                         " s (gimbal " + (p.locked ? "held" : "free") +
                         "), between nodes: solver.coefficients = \"tables\" is inaccurate there");
  }
}

}  // namespace

RunSetup buildRun(const RunCase& c) { return buildRun(c, runCaseDataProgram(c)); }

RunSetup buildRun(const RunCase& c, const DataProgramResult& data) {
  RunSetup s;
  WindSetup wind;
  static_cast<Problem&>(s) = buildCaseProblem(c, data, &wind);
  s.run_case = c;
  s.wind_t_ref = wind.t_ref, s.wind_h_ref = wind.h_ref;
  s.input_files = {c.file, c.vehicle};
  for (const std::string& f : vehicleTableFiles(c.vehicle)) s.input_files.push_back(f);
  if (c.wind.kind != "none") s.input_files.push_back(c.wind.profile_file);
  if (!c.aero_table.empty()) s.input_files.push_back(c.aero_table);
  for (const std::string& p : s.data.placeholders) s.placeholders.push_back("vehicle " + p);
  if (wind.placeholder) s.placeholders.push_back("wind profile " + c.wind.profile_file + " [placeholder]");
  if (!s.data.cascade_error.empty())  // buildProblem refused it for RKG
    s.warnings.push_back(c.vehicle + ": " + s.data.cascade_error + " (not used: " +
                         (c.solver == SolverKind::Cvode ? "CVODE" : "ARKODE") + " runs the LU path)");
  if (c.solver == SolverKind::Rkg && c.rkg_coefficients == RkgCoefficients::Tables)
    warnTablesConditioning(s.data, c.interp, c.vehicle, s.warnings);
  return s;
}

void addResolvedAttributes(const RunSetup& s, std::map<std::string, std::string>& config, ProvenanceAttrs& prov) {
  config["wind.t_ref_resolved"] = formatNumber(s.wind_t_ref, 17);
  config["wind.h_ref_resolved"] = formatNumber(s.wind_h_ref, 17);
  std::string lines;
  for (const std::string& p : s.placeholders) lines += (lines.empty() ? "" : "\n") + p;
  prov["placeholders"] = lines;
  prov["coefficient_file"] = s.run_case.coefficient_file;  // "" = the Data Program ran in memory
  prov["coefficient_content_hash"] = s.data.content_hash;
}

namespace {

// The set-up's warnings (one line each, as stderr showed them) into the root attribute `warnings`.
void addWarnings(const RunSetup& s, ProvenanceAttrs& prov) {
  std::string lines;
  for (const std::string& w : s.warnings) lines += (lines.empty() ? "" : "\n") + w;
  prov["warnings"] = lines;
}

}  // namespace

void writeRunFile(const std::string& path, const RunSetup& s, const RunOutcome& run, ProvenanceAttrs prov) {
  std::map<std::string, std::string> config = runCaseAttributes(s.run_case);
  config["solver.integrator"] = run.status.integrator;  // a caller's own integrator replaces the case's
  addResolvedAttributes(s, config, prov);
  addWarnings(s, prov);
  writeRunH5(path, run.record, run.solution.stats, run.status, config, prov);
}

}  // namespace lvsim
