#pragma once
// The provenance attributes every output file carries.
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"

namespace lvsim {

// Version, git commit, compiler, library versions, creation time, command line and, per input file
// (suffix "", "_2", "_3" ...): input_file (the path as given), input_relpath (relative to the
// directory holding every input: extracted under one directory the files find each other again),
// input_text (its full text) and input_sha256 (of that text).
ProvenanceAttrs makeProvenance(int argc, char** argv, const std::vector<std::string>& input_files);

// The CSV files a vehicle description reads (every `file = "..."` of its tables, resolved against
// its directory as the reader does), in order of appearance, each once.
std::vector<std::string> vehicleTableFiles(const std::string& vehicle_toml);

}  // namespace lvsim
