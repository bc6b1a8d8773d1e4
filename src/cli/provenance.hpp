#pragma once
// The provenance attributes every output file carries.
#include <string>

#include "io/data_output.hpp"

namespace lvsim {

// Version, git commit, compiler, library versions, creation time, command line and the full text
// of each input file (as input_text, input_text_2 ...).
ProvenanceAttrs makeProvenance(int argc, char** argv, const std::vector<std::string>& input_files);

}  // namespace lvsim
