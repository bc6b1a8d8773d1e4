#include "cli/provenance.hpp"

#include <H5public.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <chrono>
#include <ctime>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "lvsim/version.hpp"

namespace lvsim {

namespace {

std::string readText(const std::string& file) {
  std::ifstream in(file);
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

}  // namespace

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
  for (std::size_t i = 0; i < input_files.size(); ++i) {
    const std::string suffix = i == 0 ? "" : "_" + std::to_string(i + 1);
    p["input_file" + suffix] = input_files[i];
    p["input_text" + suffix] = readText(input_files[i]);
  }
  return p;
}

}  // namespace lvsim
