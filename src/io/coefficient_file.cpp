#include "lvsim/io/coefficient_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/sha256.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;

std::string variantName(Variant v) { return v == Variant::Resolved ? "resolved" : "1967-literal"; }

std::string fileBytes(const std::string& path, const std::string& named_by) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(named_by, "", 0, "cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each part as "NAME SIZE\n" BYTES "\n": no two different input sets concatenate alike.
void hashPart(Sha256& h, const std::string& name, const std::string& bytes) {
  h.update(name + " " + std::to_string(bytes.size()) + "\n").update(bytes).update("\n", 1);
}

// One dataset of a group, as long as the time scale.
std::vector<double> column(const H5Reader& r, const std::string& group, const std::string& name, std::size_t n) {
  const std::string obj = group + "/" + name;
  std::vector<double> v;
  try {
    v = r.readSeries(obj);
  } catch (const InputError&) {  // looked up only then: a lookup per dataset costs as much as reading it
    if (!r.exists(obj)) throw InputError(r.path(), obj, 0, "missing dataset: not a complete coefficient file");
    throw;
  }
  if (v.size() != n)
    throw InputError(r.path(), obj, 0, std::to_string(v.size()) + " values for " + std::to_string(n) + " time nodes");
  return v;
}

std::vector<Section2> readSection2(const H5Reader& r, const std::vector<double>& t) {
  std::vector<std::vector<double>> cols;  // in visitSection2 order, as the writer stored them
  Section2 probe;
  visitSection2([&](const FieldInfo& f, double&) { cols.push_back(column(r, "section2", fieldName(f.name, f.i, f.k), t.size())); },
                probe);
  std::vector<Section2> out(t.size());
  for (std::size_t n = 0; n < t.size(); ++n) {
    out[n].t = t[n];
    std::size_t j = 0;
    visitSection2([&](const FieldInfo&, double& x) { x = cols[j++][n]; }, out[n]);
  }
  return out;
}

std::vector<CascadeCoefficients> readCascade(const H5Reader& r, const std::string& group, std::size_t nodes, bool locked) {
  std::vector<CascadeCoefficients> out(nodes);
  for (CascadeCoefficients& k : out) k.locked = locked;
  visitCascadeColumns([&](const std::string& name, const char*, const std::string&, auto get) {
    const std::vector<double> v = column(r, group, name, nodes);
    for (std::size_t n = 0; n < nodes; ++n) get(out[n]) = v[n];
  });
  return out;
}

// The reference trajectory: /physical at the file's nodes (every node of the vehicle).
TrajectoryColumns readTrajectory(const H5Reader& r, const std::vector<double>& t) {
  TrajectoryColumns c;
  c.t = t;
  c.altitude = column(r, "physical", "altitude", t.size());
  c.V = column(r, "physical", "V", t.size());
  c.mach = column(r, "physical", "mach", t.size());
  c.q = column(r, "physical", "q", t.size());
  c.chi_c = column(r, "physical", "chi_c", t.size());
  return c;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string requiredStringAttr(const H5Reader& r, const std::string& name) {
  if (!r.hasAttr("/", name)) throw InputError(r.path(), name, 0, "missing attribute: not a complete coefficient file");
  return r.stringAttr("/", name);
}

}  // namespace

std::string coefficientContentHash(const std::string& vehicle_file, Variant variant) {
  Sha256 h;
  h.update("lvsim coefficient file schema " + std::to_string(kCoefficientSchemaVersion) + "\nvariant " +
           variantName(variant) + "\n");
  hashPart(h, "vehicle", fileBytes(vehicle_file, vehicle_file));
  const fs::path dir = fs::path(vehicle_file).parent_path();
  for (const std::string& f : vehicleTableFiles(vehicle_file))
    hashPart(h, fs::path(f).lexically_relative(dir).generic_string(), fileBytes(f, vehicle_file));
  return "sha256:" + h.hexDigest();
}

CoefficientFile readCoefficientFile(const std::string& path) {
  CoefficientFile f;
  f.path = path;
  const H5Reader r(path);
  if (!r.hasAttr("/", "coefficient_schema_version"))
    throw InputError(path, "coefficient_schema_version", 0, "missing: not a coefficient file written by lvsim data");
  const std::int64_t version = r.intAttr("/", "coefficient_schema_version");
  if (version != kCoefficientSchemaVersion)
    throw InputError(path, "coefficient_schema_version", 0,
                     "schema version " + std::to_string(version) + ", this lvsim reads version " +
                         std::to_string(kCoefficientSchemaVersion) + " only; rerun lvsim data");
  f.content_hash = requiredStringAttr(r, "content_hash");
  const std::string variant = requiredStringAttr(r, "variant");
  if (variant != "resolved" && variant != "1967-literal") throw InputError(path, "variant", 0, "unknown variant '" + variant + "'");
  DataProgramResult& d = f.data;
  d.variant = variant == "resolved" ? Variant::Resolved : Variant::Literal1967;
  if (!r.exists("section2/time")) throw InputError(path, "section2/time", 0, "missing dataset: not a complete coefficient file");
  const std::vector<double> t = r.readSeries("section2/time");
  if (t.size() < 2) throw InputError(path, "section2/time", 0, "fewer than 2 time nodes");
  d.trajectory = readTrajectory(r, t);
  d.coefficients = readSection2(r, t);
  d.cascade_free = readCascade(r, "cascade_free", t.size(), false);
  d.cascade_locked = readCascade(r, "cascade_locked", t.size(), true);
  d.placeholders = splitLines(requiredStringAttr(r, "placeholders"));
  d.content_hash = f.content_hash;
  return f;
}

CoefficientFile loadCoefficientsFor(const std::string& path, const std::string& vehicle_file, Variant variant) {
  CoefficientFile f = readCoefficientFile(path);
  const std::string expected = coefficientContentHash(vehicle_file, variant);
  if (f.content_hash != expected)
    throw InputError(path, "content_hash", 0,
                     "computed from other inputs than " + vehicle_file + " (variant " + variantName(variant) +
                         "): file " + f.content_hash + ", vehicle " + expected + "; rerun lvsim data");
  return f;
}

}  // namespace lvsim
