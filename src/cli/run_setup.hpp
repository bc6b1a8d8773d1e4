#pragma once
// Wiring of a run: case -> vehicle -> Data Program -> coefficient tables, wind -> the closed-loop
// model and its initial state. Shared by `lvsim run` and the tests of the run paths.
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
  std::vector<std::string> input_files;  // case, vehicle (for provenance; text files)
  std::string coefficient_file, coefficient_hash;  // io/coefficient_file.hpp RunCoefficients
};

// Throws InputError naming the case or vehicle file on anything malformed or inconsistent.
// threads: for a Data Program computed in memory (<= 0: the machine's cores).
RunSetup buildRun(const RunCase& c, int threads = 0);

}  // namespace lvsim
