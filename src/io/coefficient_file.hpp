#pragma once
// The coefficient file (what `lvsim data` writes) as simulation input: the 1967 hand-off, the Data
// Program's tables fed to the simulation. The file carries a content hash of everything it was
// computed from; a run recomputes the hash from its case's vehicle and refuses a mismatch.
// Schema: docs/hdf5-schema.md, "Data Program (coefficient) file".
#include <string>

#include "lvsim/io/data_output.hpp"

namespace lvsim {

// "sha256:<hex>" over the schema version (kCoefficientSchemaVersion), the variant, the vehicle
// file's bytes and those of every table file it references (vehicleTableFiles), each named by its
// path relative to the vehicle's directory. Absolute paths are not hashed: a copy of the inputs
// elsewhere still matches. Throws InputError naming a file that cannot be read.
std::string coefficientContentHash(const std::string& vehicle_file, Variant variant);

struct CoefficientFile {
  std::string path;
  std::string content_hash;  // as recorded in the file
  // What a run uses: variant, trajectory, coefficients, both cascade sets, placeholders and the
  // cascade error. points, modes and diagnostics are not read (empty).
  DataProgramResult data;
};

// Throws InputError(path, object, 0, what) for a file that is not HDF5 or is truncated, is not a
// coefficient file (no coefficient_schema_version: a run file, say), has another schema version,
// or lacks a dataset or has one of the wrong length.
CoefficientFile readCoefficientFile(const std::string& path);

// readCoefficientFile, then the check against the case: the file's hash must equal
// coefficientContentHash(vehicle_file, variant), else InputError naming both files.
CoefficientFile loadCoefficientsFor(const std::string& path, const std::string& vehicle_file, Variant variant);

}  // namespace lvsim
