#pragma once
// The run file (`lvsim run CASE.toml -o run.h5`): writeRunH5 writes what the run recorder
// (sim/run_recorder.hpp) recorded, in the layout of docs/hdf5-schema.md ("Run-file schema"), the
// same for every integrator.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/io/data_output.hpp"
#include "lvsim/sim/run_recorder.hpp"

namespace lvsim {

// Units of the time derivative of a quantity in `units`: "rad" -> "rad/s", "rad s" -> "rad",
// "m/s" -> "m/s^2", "1" -> "1/s".
std::string perSecond(const std::string& units);

// Writes the run file (temporary file + rename: `path` never holds a partial file). A failed run
// is written the same way with status "failed". Throws OutputError on an inconsistent record or
// status (sizes, unknown event kind or integrator, a failed status without message) or a write
// failure.
void writeRunH5(const std::string& path, const RunRecord& rec, const SolverStats& stats, const RunStatusInfo& status,
                const std::map<std::string, std::string>& config_attrs, const ProvenanceAttrs& prov);

}  // namespace lvsim
