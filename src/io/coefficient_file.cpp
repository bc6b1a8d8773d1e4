#include "io/coefficient_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/content_hash.hpp"
#include "io/data_output.hpp"
#include "io/errors.hpp"
#include "io/h5file.hpp"
#include "io/toml_section.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;

std::string variantName(Variant v) { return v == Variant::Resolved ? "resolved" : "1967-literal"; }

std::string fileBytes(const std::string& path, const std::string& named_by, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in.good() && !in.eof()) throw InputError(named_by, key, 0, "cannot read " + path);
  if (!in.is_open()) throw InputError(named_by, key, 0, "cannot open " + path);
  return s.str();
}

// Every `file = "..."` string in the vehicle document, as (key path, value), in document-key order
// (toml++ tables are ordered maps; arrays in element order).
void collectFileKeys(const toml::node& node, const std::string& path,
                     std::vector<std::pair<std::string, std::string>>& out) {
  if (const toml::table* t = node.as_table()) {
    for (const auto& [k, v] : *t) {
      const std::string key = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      if (k.str() == "file" && v.is_string())
        out.emplace_back(key, *v.value<std::string>());
      else
        collectFileKeys(v, key, out);
    }
  } else if (const toml::array* a = node.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) collectFileKeys(*a->get(i), path + "[" + std::to_string(i) + "]", out);
  }
}

void hashPart(Sha256& h, const std::string& role, const std::string& bytes) {
  h.update(role + " " + std::to_string(bytes.size()) + "\n");
  h.update(bytes);
  h.update("\n");
}

// One dataset of a group, as long as the time scale.
std::vector<double> column(const H5Reader& r, const std::string& group, const std::string& name, std::size_t n) {
  const std::string obj = group + "/" + name;
  if (!r.exists(obj)) throw InputError(r.path(), obj, 0, "missing dataset: not a complete coefficient file");
  std::vector<double> v = r.readSeries(obj);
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
  char buf[16];
  for (int n = 67; n <= 163; ++n) {
    if (!cascadeKUsed(n)) continue;
    std::snprintf(buf, sizeof buf, "K%03d", n);
    const std::vector<double> v = column(r, group, buf, nodes);
    for (std::size_t i = 0; i < nodes; ++i) out[i].K[n] = v[i];
  }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const std::vector<double> v = column(r, group, "C_" + std::to_string(j + 1) + std::to_string(i + 1), nodes);
      for (std::size_t q = 0; q < nodes; ++q) out[q].C(j, i) = v[q];
    }
  for (int n = 1; n <= 9; ++n) {
    const std::vector<double> v = column(r, group, "Q" + std::to_string(n), nodes);
    for (std::size_t q = 0; q < nodes; ++q) out[q].Q[n] = v[q];
  }
  const std::vector<double> cond = column(r, group, "cond_A_se", nodes);
  for (std::size_t q = 0; q < nodes; ++q) out[q].cond_A_se = cond[q];
  return out;
}

std::vector<NodeDiagnostics> readDiagnostics(const H5Reader& r, std::size_t nodes) {
  std::vector<NodeDiagnostics> out(nodes);
  const auto col = [&](const char* name) { return column(r, "diagnostics", name, nodes); };
  const std::vector<double> asym = col("asymmetry"), chol = col("cholesky_ok"), det = col("det_M"), cond = col("cond_M"),
                            free = col("cond_A_se_free"), locked = col("cond_A_se_locked");
  for (std::size_t q = 0; q < nodes; ++q)
    out[q] = {asym[q], chol[q] != 0, det[q], cond[q], free[q], locked[q]};
  return out;
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

std::string coefficientContentHash(const std::string& vehicle_file, Variant variant) {
  const toml::table doc = parseTomlFile(vehicle_file);
  std::vector<std::pair<std::string, std::string>> files;
  collectFileKeys(doc, "", files);
  Sha256 h;
  h.update("lvsim coefficient file schema " + std::to_string(kCoefficientSchemaVersion) + "\nvariant " +
           variantName(variant) + "\n");
  hashPart(h, "vehicle", fileBytes(vehicle_file, vehicle_file, ""));
  for (const auto& [key, rel] : files) {
    const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(vehicle_file).parent_path() / rel;
    hashPart(h, key + " = " + rel, fileBytes(p.string(), vehicle_file, key));
  }
  return "sha256:" + h.hexDigest();
}

CoefficientFile readCoefficientFile(const std::string& path) {
  CoefficientFile f;
  f.path = path;
  const H5Reader r(path);
  if (!r.hasAttr("/", "coefficient_schema_version"))
    throw InputError(path, "coefficient_schema_version", 0, "not a coefficient file written by lvsim data");
  const std::int64_t version = r.intAttr("/", "coefficient_schema_version");
  if (version != kCoefficientSchemaVersion)
    throw InputError(path, "coefficient_schema_version", 0,
                     "schema version " + std::to_string(version) + ", this lvsim reads version " +
                         std::to_string(kCoefficientSchemaVersion));
  f.content_hash = r.stringAttr("/", "content_hash");
  const std::string variant = r.stringAttr("/", "variant");
  if (variant != "resolved" && variant != "1967-literal") throw InputError(path, "variant", 0, "unknown variant '" + variant + "'");
  DataProgramResult& d = f.data;
  d.variant = variant == "resolved" ? Variant::Resolved : Variant::Literal1967;
  const std::vector<double> t = r.readSeries("section2/time");
  if (t.empty()) throw InputError(path, "section2/time", 0, "no time nodes");
  d.coefficients = readSection2(r, t);
  d.cascade_free = readCascade(r, "cascade_free", t.size(), false);
  d.cascade_locked = readCascade(r, "cascade_locked", t.size(), true);
  d.diagnostics = readDiagnostics(r, t.size());
  d.placeholders = splitLines(r.stringAttr("/", "placeholders"));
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

RunCoefficients runCoefficients(const RunCase& c, const VehicleDescription& v, int threads) {
  RunCoefficients r;
  if (!c.coefficients.empty()) {
    CoefficientFile f = loadCoefficientsFor(c.coefficients, c.vehicle, c.variant);
    r.data = std::move(f.data);
    r.file = f.path;
    r.content_hash = f.content_hash;
    return r;
  }
  DataProgramOptions o;
  o.threads = threads;
  if (c.interp == Interp::Linear) {
    o.t_begin = c.t0;
    if (c.t_final > 0) o.t_end = c.t_final;
  }
  try {
    r.data = runDataProgram(v, c.variant, o);
  } catch (const std::domain_error& e) {
    throw InputError(c.vehicle, "", 0, e.what());
  }
  r.content_hash = coefficientContentHash(c.vehicle, c.variant);
  return r;
}

}  // namespace lvsim
