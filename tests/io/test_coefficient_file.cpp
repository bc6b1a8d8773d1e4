// The coefficient file: a Data Program written by writeDataProgramH5 and read back by
// readCoefficientFile is bitwise the same; the content hash follows the vehicle's files and the
// variant; the Data Program's node window and thread count. (Command level:
// tests/cli/check_coefficients_cli.sh.)
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "lvsim/io/coefficient_file.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/vehicle_toml.hpp"

using namespace lvsim;
namespace fs = std::filesystem;

namespace {

const std::string kVehicle = std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml";

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every number a run uses, bit for bit: coefficients, both cascade sets, the trajectory.
void expectBitwiseEqual(const DataProgramResult& a, const DataProgramResult& b) {
  ASSERT_EQ(a.coefficients.size(), b.coefficients.size());
  for (std::size_t n = 0; n < a.coefficients.size(); ++n) {
    Section2 x = a.coefficients[n], y = b.coefficients[n];
    EXPECT_TRUE(sameBits(x.t, y.t));
    visitSection2([&](const FieldInfo& f, double& u, double& v) { EXPECT_TRUE(sameBits(u, v)) << f.name << " node " << n; }, x, y);
    for (bool locked : {false, true}) {
      CascadeCoefficients p = (locked ? a.cascade_locked : a.cascade_free)[n], q = (locked ? b.cascade_locked : b.cascade_free)[n];
      std::vector<double> u, v;
      visitCascadeColumns([&](const std::string&, const char*, const std::string&, auto get) {
        u.push_back(get(p));
        v.push_back(get(q));
      });
      EXPECT_TRUE(sameBits(u, v)) << "cascade, locked " << locked << ", node " << n;
      EXPECT_EQ(p.locked, q.locked);
    }
  }
  const TrajectoryColumns &s = a.trajectory, &r = b.trajectory;
  EXPECT_TRUE(sameBits(s.t, r.t) && sameBits(s.altitude, r.altitude) && sameBits(s.V, r.V) && sameBits(s.mach, r.mach) &&
              sameBits(s.q, r.q) && sameBits(s.chi_c, r.chi_c));
  EXPECT_EQ(a.placeholders, b.placeholders);
  EXPECT_EQ(a.variant, b.variant);
}

DataProgramResult window(const DataProgramResult& r, std::size_t lo, std::size_t hi) {
  DataProgramResult w = r;
  const auto cut = [&](auto& v) { v.assign(v.begin() + static_cast<long>(lo), v.begin() + static_cast<long>(hi) + 1); };
  cut(w.coefficients), cut(w.cascade_free), cut(w.cascade_locked);
  return w;
}

}  // namespace

TEST(CoefficientFile, RoundTripIsBitwise) {
  const DataProgramResult r = runDataProgram(readVehicleToml(kVehicle), Variant::Resolved);
  const std::string path = (fs::temp_directory_path() / "lvsim_test_coefficients.h5").string();
  const std::string hash = coefficientContentHash(kVehicle, Variant::Resolved);
  writeDataProgramH5(path, r, {{"title", "test"}}, hash);
  const CoefficientFile f = readCoefficientFile(path);
  EXPECT_EQ(f.content_hash, hash);
  EXPECT_EQ(f.data.content_hash, hash);
  expectBitwiseEqual(r, f.data);
  EXPECT_NO_THROW(loadCoefficientsFor(path, kVehicle, Variant::Resolved));
  EXPECT_THROW(loadCoefficientsFor(path, kVehicle, Variant::Literal1967), InputError);
  fs::remove(path);
}

// The hash covers the vehicle text, every referenced table file and the variant, and nothing
// else: a copy of the inputs in another directory has the same hash; one more byte in a
// referenced file changes it.
TEST(CoefficientFile, ContentHashFollowsTheInputs) {
  const std::string kVehicle = std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml";  // has table files
  const fs::path dir = fs::temp_directory_path() / "lvsim_test_hash";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<std::string> tables = vehicleTableFiles(kVehicle);
  ASSERT_FALSE(tables.empty());
  const fs::path src = fs::path(kVehicle).parent_path();
  fs::copy(kVehicle, dir / "v.toml");
  for (const std::string& t : tables) {
    const fs::path rel = fs::path(t).lexically_relative(src);
    fs::create_directories((dir / rel).parent_path());
    fs::copy(t, dir / rel);
  }
  const std::string h0 = coefficientContentHash(kVehicle, Variant::Resolved);
  EXPECT_EQ(h0.size(), 71u);
  EXPECT_EQ(coefficientContentHash((dir / "v.toml").string(), Variant::Resolved), h0);
  EXPECT_NE(coefficientContentHash(kVehicle, Variant::Literal1967), h0);
  { std::ofstream(dir / fs::path(tables.front()).lexically_relative(src), std::ios::app) << "\n"; }
  EXPECT_NE(coefficientContentHash((dir / "v.toml").string(), Variant::Resolved), h0);
  fs::remove_all(dir);
}

// Threads: the same numbers for 1, 2 and more threads than nodes. Window: the nodes covering
// [t_begin, t_end] and bitwise the same values there; the trajectory still at every node.
TEST(DataProgram, ThreadsAndWindowDoNotChangeTheNumbers) {
  const VehicleDescription v = readVehicleToml(kVehicle);
  const DataProgramResult one = runDataProgram(v, Variant::Resolved);
  for (int threads : {2, 64}) {
    DataProgramOptions o;
    o.threads = threads;
    expectBitwiseEqual(one, runDataProgram(v, Variant::Resolved, o));
  }
  DataProgramOptions w;
  w.t_begin = 15, w.t_end = 30;  // nodes every 10 s: 10, 20, 30
  const DataProgramResult part = runDataProgram(v, Variant::Resolved, w);
  ASSERT_EQ(part.coefficients.size(), 3u);
  EXPECT_EQ(part.coefficients.front().t, 10.0);
  EXPECT_EQ(part.coefficients.back().t, 30.0);
  EXPECT_EQ(part.points.size(), 3u);
  expectBitwiseEqual(window(one, 1, 3), part);
  w.t_begin = 20, w.t_end = 20;  // on a node: that node alone
  EXPECT_EQ(runDataProgram(v, Variant::Resolved, w).coefficients.size(), 1u);
  w.t_begin = 40, w.t_end = 42;  // inside one interval: its two ends
  EXPECT_EQ(runDataProgram(v, Variant::Resolved, w).coefficients.size(), 2u);
}
