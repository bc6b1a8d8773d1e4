#pragma once
// The wind file (`lvsim wind ... --h5 wind.h5`): the profile on its altitude knots and, with a
// reference trajectory, alpha_w on its times, in the run-file conventions (dimension scales
// `altitude` and `time`, units and long_name on every dataset, provenance on the root;
// docs/wind.md "HDF5 output").
#include <string>

#include "lvsim/io/data_output.hpp"  // ProvenanceAttrs
#include "lvsim/model/wind.hpp"

namespace lvsim {

// /profile (altitude scale) and, if w and alpha_w are given, /alpha_w (time scale). Temporary file
// + rename. Throws OutputError on a write failure.
void writeWindH5(const std::string& path, const WindSetup& s, const WindExcitation* w, const Table1D* alpha_w,
                 const ProvenanceAttrs& prov);

}  // namespace lvsim
