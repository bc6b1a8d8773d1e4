#pragma once
// The trim file (`lvsim trim CASE.toml -o trim.h5`): one row per frozen flight time, the trimmed
// state and signals (alpha, beta, beta_A, phi, eta_i, Ys_j, BM_x, accel ...) and KINSOL's report,
// in the run-file conventions (dimension scale `time`, units and long_name on every dataset,
// provenance on the root; docs/hdf5-schema.md, "Trim file").
#include <map>
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"
#include "lvsim/sim/trim.hpp"

namespace lvsim {

struct TrimTable {
  std::vector<std::string> output_names, output_units;  // ClosedLoopVehicle::outputNames/outputUnits
  TrimSpec spec;
  std::vector<TrimResult> points;                        // in time order
};

// Temporary file + rename. Throws OutputError on an empty or inconsistent table or a write failure.
void writeTrimH5(const std::string& path, const TrimTable& table, const std::map<std::string, std::string>& config_attrs,
                 const ProvenanceAttrs& prov);

}  // namespace lvsim
