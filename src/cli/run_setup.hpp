#pragma once
// A run of `lvsim run` (and of the commands built on it: trim, study): the case's problem
// (io/run_case.hpp, sim/problem.hpp) plus what the run file records about its inputs.
#include <limits>
#include <string>
#include <vector>

#include "io/run_case.hpp"

namespace lvsim {

struct RunSetup : Problem {
  RunCase run_case;
  double wind_t_ref = std::numeric_limits<double>::quiet_NaN();  // resolved trigger time (s), synthetic kinds
  double wind_h_ref = std::numeric_limits<double>::quiet_NaN();  // resolved reference altitude (m)
  std::vector<std::string> input_files;   // case, vehicle, its table CSVs, wind profile, aero table (provenance)
  std::vector<std::string> placeholders;  // inputs marked placeholder: vehicle (grade E/R/GAP), wind file
};

// Throws InputError naming the case or vehicle file on anything malformed or inconsistent. Warns
// on stderr where the vehicle's cascade is unusable but not used (CVODE, ARKODE) and where the
// RKG `tables` mode interpolates across an ill-conditioned A_se.
RunSetup buildRun(const RunCase& c);
// The same on the case's Data Program computed beforehand (runCaseDataProgram).
RunSetup buildRun(const RunCase& c, const DataProgramResult& data);

}  // namespace lvsim
