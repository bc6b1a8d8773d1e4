#pragma once
// Wiring of a run: case -> vehicle -> Data Program -> coefficient tables, wind -> the closed-loop
// model and its initial state. Shared by `lvsim run` and the tests of the run paths.
#include <limits>
#include <memory>

#include "io/run_case.hpp"
#include "model/data_program.hpp"

namespace lvsim {

struct RunSetup {
  RunCase run_case;
  DataProgramResult data;
  std::unique_ptr<ClosedLoopVehicle> model;
  Eigen::VectorXd y0;
  std::string wind_description;
  double wind_t_ref = std::numeric_limits<double>::quiet_NaN();  // resolved trigger time (s), synthetic kinds
  double wind_h_ref = std::numeric_limits<double>::quiet_NaN();  // resolved reference altitude (m)
  std::vector<std::string> input_files;   // case, vehicle, wind profile, aero table (for provenance)
  std::vector<std::string> placeholders;  // inputs marked placeholder: vehicle (grade E/R/GAP), wind file
};

// Throws InputError naming the case or vehicle file on anything malformed or inconsistent.
RunSetup buildRun(const RunCase& c);
// The same from the case's Data Program computed beforehand (by runCaseDataProgram, with the same
// vehicle and variant): a study computes it once and shares it across its runs.
RunSetup buildRun(const RunCase& c, const DataProgramResult& data);
DataProgramResult runCaseDataProgram(const RunCase& c);

}  // namespace lvsim
