#pragma once
// A simulation case (`lvsim run CASE.toml`): the simulation settings (sim/sim_case.hpp) plus the
// files they came from, read from TOML by readRunCase and written back into every output file by
// runCaseAttributes (Drake's one struct, one serializer).
#include <map>
#include <string>
#include <vector>

#include "lvsim/io/wind_io.hpp"
#include "lvsim/sim/problem.hpp"
#include "lvsim/sim/sim_case.hpp"

namespace lvsim {

struct RunCase : SimCase {
  std::string file;        // the case file itself
  std::string vehicle;     // vehicle TOML, resolved against the case file's directory
  std::string aero_table;  // C_N(t, alpha), x_cp(t, alpha) CSV, resolved ("" = none)
  WindCase wind;           // kind none = calm
  // The [solver] keys the case file sets for its own integrator (solver.kind's): an override of the
  // integrator leaves them unused and says so (overrideSolverKind).
  std::vector<std::string> integrator_keys;
};

// Throws InputError (file:line: key: what) on any malformed, missing, unknown or inconsistent key.
// Format: docs/case-format.md.
RunCase readRunCase(const std::string& file);

// Every resolved setting as flat "section.key" -> text, for the /config group of output files.
std::map<std::string, std::string> runCaseAttributes(const RunCase& c);

// An override of the [solver] key `key` (the command line's `option`) that c's integrator does not
// read is an error, as the key itself in the case file is: throws InputError naming the option.
void requireSolverKey(const RunCase& c, const std::string& key, const std::string& option);
// A command-line override of the integrator (`option`, e.g. --solver): `name` is a solver.kind name
// (unknown: InputError naming the option; so is leaving RKG on a 1967-clamp case, whose clamp only
// RKG applies). Returns the warning (one line naming the case file and
// its keys) when the case file's own integrator options are thereby not used; none otherwise. The
// caller shows it and records it with the run (RunSetup::warnings).
std::vector<std::string> overrideSolverKind(RunCase& c, const std::string& name, const std::string& option);
// A command-line override of the [solver] key `key` of c's integrator, given as text: the key's
// field list entry (sim/case_fields.hpp) gives its kind and range (a NaN, an out-of-range number
// or an unknown name is an error naming `option`). Rules between keys are the caller's.
void overrideSolverKey(RunCase& c, const std::string& key, const std::string& value, const std::string& option);

// The right-hand-side method a case uses: LU on CVODE, the cascade (exact or tables) on RKG.
AccelMethod accelMethodOf(const RunCase& c);
// Resource limits (io/input_limits.hpp): RKG step count and output samples. Throws InputError
// naming the key; readRunCase calls it, and the command line again after its overrides.
void checkRunLimits(const RunCase& c);
// The case's [wind] as the simulation layer's wind-angle source (empty for calm). Its errors are
// InputError naming the case file and the wind key; `resolved`, if given, receives the profile
// set-up the source built (trigger time and altitude, placeholder flag).
WindAngleSource windAngleSource(const RunCase& c, WindSetup* resolved = nullptr);

// The case's Data Program: read from its coefficient file (checked against the vehicle and variant
// by content hash) or computed from the vehicle file on `threads` threads (<= 0: the machine's
// cores; the same numbers for any count), with the span checked against the time nodes (no silent
// end-hold of the tables). span_only: compute only the nodes covering [t0, t_final] (a run; trim
// and linearize take every node), with linear interpolation (a natural spline is global: every node). Throws InputError naming the case, vehicle or coefficient file.
DataProgramResult runCaseDataProgram(const RunCase& c, int threads = 0, bool span_only = false);

// The case's problem on its Data Program (computed here, or beforehand by runCaseDataProgram and
// shared, as a study does): buildProblem's errors as InputError naming the case or vehicle file
// and the key.
Problem buildCaseProblem(const RunCase& c);
Problem buildCaseProblem(const RunCase& c, DataProgramResult data, WindSetup* resolved = nullptr);

}  // namespace lvsim
