#pragma once
// The coefficient file (`lvsim data` output) as simulation input: the 1967 hand-off, the Data
// Program's tables fed to the simulation. The file carries a content hash of everything it was
// computed from; a run recomputes the hash from its case's vehicle and refuses a mismatch.
// Schema: docs/hdf5-schema.md, "Data Program (coefficient) file".
#include <string>

#include "io/run_case.hpp"
#include "model/data_program.hpp"

namespace lvsim {

// Version of the coefficient-file layout; a reader refuses any other.
constexpr int kCoefficientSchemaVersion = 1;

// "sha256:<hex>" over the schema version, the variant, the vehicle file and every file its `file`
// keys reference (resolved as the vehicle reader does, against the vehicle file's directory), each
// as its key path and bytes. File paths themselves are not hashed: a moved copy still matches.
// Throws InputError naming the file that cannot be read.
std::string coefficientContentHash(const std::string& vehicle_file, Variant variant);

struct CoefficientFile {
  std::string path;
  std::string content_hash;  // as recorded in the file
  DataProgramResult data;    // points are not stored whole: data.points is empty
};

// Throws InputError(path, object, 0, what) for a file that is not HDF5, is truncated, is not a
// coefficient file, has another schema version, or lacks a dataset the simulation needs.
CoefficientFile readCoefficientFile(const std::string& path);

// readCoefficientFile, then the check against the case: the file's hash must equal
// coefficientContentHash(vehicle_file, variant), else InputError naming both files.
CoefficientFile loadCoefficientsFor(const std::string& path, const std::string& vehicle_file, Variant variant);

// The coefficients of a run, from either source: the case's coefficient file (loadCoefficientsFor
// against the case's vehicle and variant), or the Data Program of v in memory on `threads` threads,
// at the nodes covering [t0, t_final] (every node with cubic interpolation: a natural spline is
// global, so fewer knots would change it everywhere). Both give bitwise the same tables there.
struct RunCoefficients {
  DataProgramResult data;
  std::string file;          // "" when computed in memory
  std::string content_hash;  // of the inputs, either way
};
RunCoefficients runCoefficients(const RunCase& c, const VehicleDescription& v, int threads);

}  // namespace lvsim
