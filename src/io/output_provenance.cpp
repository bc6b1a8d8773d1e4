#include "lvsim/io/output_provenance.hpp"

#include <H5public.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "lvsim/io/sha256.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/version.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string isoNowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

// The directory that holds every input (lexically, of their absolute paths): stored paths are
// relative to it, so extracting them under any directory rebuilds the references between files.
fs::path commonDirectory(const std::vector<std::string>& files) {
  fs::path common;
  for (const std::string& f : files) {
    const fs::path dir = fs::absolute(f).lexically_normal().parent_path();
    if (common.empty()) {
      common = dir;
      continue;
    }
    fs::path shared;
    for (auto a = common.begin(), b = dir.begin(); a != common.end() && b != dir.end() && *a == *b; ++a, ++b)
      shared /= *a;
    common = shared;
  }
  return common;
}

void collectFileKeys(const toml::node& n, const fs::path& dir, std::vector<std::string>& out) {
  if (const toml::table* t = n.as_table()) {
    for (const auto& [k, v] : *t) {
      if (k.str() == "file" && v.is_string()) {
        const std::string f = (dir / *v.value<std::string>()).string();
        if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
      } else {
        collectFileKeys(v, dir, out);
      }
    }
  } else if (const toml::array* a = n.as_array()) {
    for (const toml::node& v : *a) collectFileKeys(v, dir, out);
  }
}

}  // namespace

std::vector<std::string> vehicleTableFiles(const std::string& vehicle_toml) {
  std::vector<std::string> out;
  collectFileKeys(parseTomlFile(vehicle_toml), fs::path(vehicle_toml).parent_path(), out);
  return out;
}

ProvenanceAttrs makeProvenance(int argc, char** argv, const std::vector<std::string>& input_files) {
  ProvenanceAttrs p;
  p["title"] = "lvsim output";
  p["source"] = std::string("lvsim ") + kVersion + " (git " + kGitCommit + ")";
  p["lvsim_version"] = kVersion;
  p["git_commit"] = kGitCommit;
  p["compiler"] = kCompiler;
  p["build_type"] = kBuildType;
  p["created"] = isoNowUtc();
  p["Conventions"] = "CF-1.8";
  p["sundials_version"] = SUNDIALS_VERSION;
  p["eigen_version"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                       std::to_string(EIGEN_MINOR_VERSION);
  p["hdf5_version"] = std::to_string(H5_VERS_MAJOR) + "." + std::to_string(H5_VERS_MINOR) + "." +
                      std::to_string(H5_VERS_RELEASE);
  p["tomlplusplus_version"] = std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
                              std::to_string(TOML_LIB_PATCH);
  std::string cmd;
  for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
  p["command_line"] = cmd;
  const fs::path common = commonDirectory(input_files);
  for (std::size_t i = 0; i < input_files.size(); ++i) {
    const std::string suffix = i == 0 ? "" : "_" + std::to_string(i + 1);
    std::string body = readText(input_files[i]);
    p["input_file" + suffix] = input_files[i];
    p["input_relpath" + suffix] = fs::absolute(input_files[i]).lexically_normal().lexically_relative(common).string();
    p["input_sha256" + suffix] = sha256Hex(body);
    p["input_text" + suffix] = std::move(body);
  }
  return p;
}

}  // namespace lvsim
