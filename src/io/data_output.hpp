#pragma once
// Output of the Data Program: an HDF5 file (one group per table set, time as a dimension scale)
// and a plain-text listing in the spirit of the 1967 printout.
#include <map>
#include <string>

#include "lvsim/model/data_program.hpp"

namespace lvsim {

// Attributes written on the file root of every output (version, git commit, command line, the full
// input text, library versions ...): assembled by the command line, written verbatim.
using ProvenanceAttrs = std::map<std::string, std::string>;

// Dataset name of one Section 2 field: "G_tl_1", "Gbar_sl_12", "U_t".
std::string fieldName(const char* name, int i, int k);

void writeDataProgramH5(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov);
void writeDataProgramListing(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov);

}  // namespace lvsim
