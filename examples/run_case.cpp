// Runs a case file through lvsim's API and writes the standard run file, as `lvsim run` does:
//   run_case CASE.toml RUN.h5
#include <iostream>

#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/run_setup.hpp"
#include "lvsim/sim/simulate.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: run_case CASE.toml RUN.h5\n";
    return 2;
  }
  try {
    lvsim::RunSetup s = lvsim::buildRun(lvsim::readRunCase(argv[1]));  // case -> vehicle -> problem
    const lvsim::RunOutcome run = lvsim::simulate(s, s.run_case);      // the case's integrator
    lvsim::writeRunFile(argv[2], s, run, lvsim::makeProvenance(argc, argv, s.input_files));
    std::cout << run.status.integrator << ": " << (run.status.ok ? "ok" : run.status.message) << ", "
              << run.record.t.size() << " samples -> " << argv[2] << "\n";
    return run.status.ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "run_case: " << e.what() << "\n";
    return 2;
  }
}
