#include "lvsim/io/output_provenance.hpp"

#include <H5public.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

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

std::string sha256Hex(const std::string& data) {
  static constexpr std::array<std::uint32_t, 64> k = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
      0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
      0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
      0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
      0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
      0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
      0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
  std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                    0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  // Padding (FIPS 180-4 §5.1.1): 0x80, zeros to 56 mod 64, the bit length big-endian.
  std::string m = data;
  const std::uint64_t bits = static_cast<std::uint64_t>(data.size()) * 8;
  m.push_back(static_cast<char>(0x80));
  while (m.size() % 64 != 56) m.push_back('\0');
  for (int i = 7; i >= 0; --i) m.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
  const auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  for (std::size_t off = 0; off < m.size(); off += 64) {
    std::array<std::uint32_t, 64> w{};
    for (int i = 0; i < 16; ++i)
      for (int b = 0; b < 4; ++b) w[i] = (w[i] << 8) | static_cast<unsigned char>(m[off + 4 * i + b]);
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = h;
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t S1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
      const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t t1 = v[7] + S1 + ch + k[i] + w[i];
      const std::uint32_t S0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
      const std::uint32_t maj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t t2 = S0 + maj;
      v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
    }
    for (int i = 0; i < 8; ++i) h[i] += v[i];
  }
  std::ostringstream out;
  for (std::uint32_t x : h) {
    char buf[9];
    std::snprintf(buf, sizeof buf, "%08x", x);
    out << buf;
  }
  return out.str();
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
    const std::string body = readText(input_files[i]);
    p["input_file" + suffix] = input_files[i];
    p["input_relpath" + suffix] = fs::absolute(input_files[i]).lexically_normal().lexically_relative(common).string();
    p["input_text" + suffix] = body;
    p["input_sha256" + suffix] = sha256Hex(body);
  }
  return p;
}

}  // namespace lvsim
