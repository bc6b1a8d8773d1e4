#pragma once
// A run of `lvsim run` (and of the commands built on it: trim, linearize, study): the case's
// problem (io/run_case.hpp, sim/problem.hpp) plus what the run file records about its inputs, and
// the run file written from it. This is the API a program drives a simulation with:
//   RunSetup s = buildRun(readRunCase(path));
//   writeRunFile(out, s, simulate(s, s.run_case), makeProvenance(argc, argv, s.input_files));
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"
#include "lvsim/io/run_case.hpp"
#include "lvsim/sim/simulate.hpp"

namespace lvsim {

struct RunSetup : Problem {
  RunCase run_case;
  double wind_t_ref = std::numeric_limits<double>::quiet_NaN();  // resolved trigger time (s), synthetic kinds
  double wind_h_ref = std::numeric_limits<double>::quiet_NaN();  // resolved reference altitude (m)
  std::vector<std::string> input_files;   // case, vehicle, its table CSVs, wind profile, aero table (provenance)
  std::vector<std::string> placeholders;  // inputs marked placeholder: vehicle (grade E/R/GAP), wind file
  // Usable but worth a line on stderr ("FILE: what"): the vehicle's cascade is unusable but not used
  // (CVODE, ARKODE), or the RKG `tables` mode interpolates across an ill-conditioned A_se.
  std::vector<std::string> warnings;
};

// Throws InputError naming the case or vehicle file on anything malformed or inconsistent.
RunSetup buildRun(const RunCase& c);
// The same on the case's Data Program computed beforehand (runCaseDataProgram: `lvsim run` computes
// only the nodes of its span, a study shares one).
RunSetup buildRun(const RunCase& c, const DataProgramResult& data);

// The resolved wind trigger (wind.t_ref_resolved [s], wind.h_ref_resolved [m]; "nan" where the
// case has none) into /config, the placeholder list into the root attribute `placeholders`, the
// coefficient file and its content hash into `coefficient_file`, `coefficient_content_hash` ("" when
// the Data Program ran in memory).
void addResolvedAttributes(const RunSetup& s, std::map<std::string, std::string>& config, ProvenanceAttrs& prov);

// The standard run file (docs/hdf5-schema.md) of a run of `s`: the record, statistics and status,
// the case's /config with the resolved values and solver.integrator naming the integrator that ran
// (a registered one replaces the case's), and `prov` (makeProvenance). Throws OutputError.
void writeRunFile(const std::string& path, const RunSetup& s, const RunOutcome& run, ProvenanceAttrs prov);

}  // namespace lvsim
