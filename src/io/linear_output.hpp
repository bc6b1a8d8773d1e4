#pragma once
// The linearization file (`lvsim linearize CASE.toml -o lin.h5`, docs/hdf5-schema.md,
// "Linearization file"): per frozen flight time the closed- and open-loop eigenvalues with their
// mode identification, L(jw) on one frequency grid, every gain/phase crossing with its class, the
// per-time margins and the loop vectors b, c; dimension scales time, omega, eigen, crossing, state,
// flex_mode; units and long_name on every dataset; provenance on the root; /config.
#include <map>
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"
#include "lvsim/sim/linear.hpp"

namespace lvsim {

struct LinearTable {
  ModeGroups groups;
  std::vector<std::string> state_names, state_units;
  TrimSpec spec;
  std::vector<double> omega;            // the common grid of every point
  double omega_min = 0, omega_max = 0;  // the command's range
  int points_per_decade = 0;
  std::vector<FrozenResponse> points;   // in time order
};

// Temporary file + rename. Throws OutputError on an empty or inconsistent table or a write failure.
void writeLinearH5(const std::string& path, const LinearTable& table, const std::map<std::string, std::string>& config_attrs,
                   const ProvenanceAttrs& prov);

}  // namespace lvsim
