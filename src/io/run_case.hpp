#pragma once
// A simulation case (`lvsim run CASE.toml`): the simulation settings (sim/sim_case.hpp) plus the
// files they came from, read from TOML by readRunCase and written back into every output file by
// runCaseAttributes (Drake's one struct, one serializer).
#include <map>
#include <string>
#include <vector>

#include "io/wind_io.hpp"
#include "sim/problem.hpp"
#include "sim/sim_case.hpp"

namespace lvsim {

struct RunCase : SimCase {
  std::string file;        // the case file itself
  std::string vehicle;     // vehicle TOML, resolved against the case file's directory
  std::string aero_table;  // C_N(t, alpha), x_cp(t, alpha) CSV, resolved ("" = none)
  WindCase wind;           // kind "none" = calm
};

// Throws InputError (file:line: key: what) on any malformed, missing, unknown or inconsistent key.
// Format: docs/case-format.md.
RunCase readRunCase(const std::string& file);

// Every resolved setting as flat "section.key" -> text, for the /config group of output files.
std::map<std::string, std::string> runCaseAttributes(const RunCase& c);

// The case's [wind] as the simulation layer's wind-angle source (empty for calm). Its errors are
// InputError naming the case file and the wind key.
WindAngleSource windAngleSource(const RunCase& c);

// The case's problem: the vehicle file read, the wind built, buildProblem's errors as InputError
// naming the case or vehicle file and the key.
Problem buildCaseProblem(const RunCase& c);

}  // namespace lvsim
