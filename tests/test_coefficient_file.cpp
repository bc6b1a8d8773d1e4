// The coefficient file: SHA-256 against the FIPS 180-4 examples; a Data Program written by
// writeDataProgramH5 and read back by readCoefficientFile is bitwise the same; the content hash
// follows the vehicle's referenced files and the variant; the Data Program's node window and thread
// count. (The command-level checks are tests/check_coefficients_cli.sh.)
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/coefficient_file.hpp"
#include "io/content_hash.hpp"
#include "io/data_output.hpp"
#include "io/errors.hpp"
#include "io/vehicle_toml.hpp"

using namespace lvsim;
namespace fs = std::filesystem;

namespace {

const std::string kVehicle = std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml";

std::string sha(const std::string& s) {
  Sha256 h;
  h.update(s);
  return h.hexDigest();
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every number of two results compared bit for bit.
void expectBitwiseEqual(const DataProgramResult& a, const DataProgramResult& b) {
  ASSERT_EQ(a.coefficients.size(), b.coefficients.size());
  for (std::size_t n = 0; n < a.coefficients.size(); ++n) {
    Section2 x = a.coefficients[n], y = b.coefficients[n];
    EXPECT_TRUE(sameBits(x.t, y.t));
    visitSection2([&](const FieldInfo& f, double& u, double& v) { EXPECT_TRUE(sameBits(u, v)) << f.name << " node " << n; }, x, y);
    const CascadeCoefficients* ka[2] = {&a.cascade_free[n], &a.cascade_locked[n]};
    const CascadeCoefficients* kb[2] = {&b.cascade_free[n], &b.cascade_locked[n]};
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(std::memcmp(ka[s]->K.data(), kb[s]->K.data(), sizeof ka[s]->K), 0) << "K, node " << n;
      EXPECT_EQ(std::memcmp(ka[s]->Q.data(), kb[s]->Q.data(), sizeof ka[s]->Q), 0) << "Q, node " << n;
      EXPECT_EQ(std::memcmp(ka[s]->C.data(), kb[s]->C.data(), 9 * sizeof(double)), 0) << "C, node " << n;
      EXPECT_TRUE(sameBits(ka[s]->cond_A_se, kb[s]->cond_A_se));
      EXPECT_EQ(ka[s]->locked, kb[s]->locked);
    }
    EXPECT_TRUE(sameBits(a.diagnostics[n].cond_M, b.diagnostics[n].cond_M));
  }
  EXPECT_EQ(a.placeholders, b.placeholders);
  EXPECT_EQ(a.variant, b.variant);
}

}  // namespace

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(sha("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  Sha256 split;  // the same bytes fed in pieces across block boundaries
  split.update("abcdbcdecdefdefgefghfghighij");
  split.update("hijkijkljklmklmnlmnomnopnopq");
  EXPECT_EQ(split.hexDigest(), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(CoefficientFile, RoundTripIsBitwise) {
  const VehicleDescription v = readVehicleToml(kVehicle);
  const DataProgramResult r = runDataProgram(v, Variant::Resolved);
  const std::string path = (fs::temp_directory_path() / "lvsim_test_coefficients.h5").string();
  const std::string hash = coefficientContentHash(kVehicle, Variant::Resolved);
  writeDataProgramH5(path, r, {{"title", "test"}}, hash);
  const CoefficientFile f = readCoefficientFile(path);
  EXPECT_EQ(f.content_hash, hash);
  expectBitwiseEqual(r, f.data);
  EXPECT_NO_THROW(loadCoefficientsFor(path, kVehicle, Variant::Resolved));
  EXPECT_THROW(loadCoefficientsFor(path, kVehicle, Variant::Literal1967), InputError);
  fs::remove(path);
}

// The hash covers the vehicle text, every referenced file and the variant, and nothing else: a
// copy of the inputs in another directory has the same hash; one changed byte of a referenced
// file changes it.
TEST(CoefficientFile, ContentHashFollowsTheInputs) {
  const std::string ref = std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml";
  const fs::path dir = fs::temp_directory_path() / "lvsim_test_hash";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(ref, dir / "v.toml");
  fs::copy(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506", dir / "saturn_v_as506", fs::copy_options::recursive);
  const std::string h0 = coefficientContentHash(ref, Variant::Resolved);
  EXPECT_EQ(coefficientContentHash((dir / "v.toml").string(), Variant::Resolved), h0);
  EXPECT_NE(coefficientContentHash(ref, Variant::Literal1967), h0);
  { std::ofstream(dir / "saturn_v_as506" / "trajectory.csv", std::ios::app) << "\n"; }
  EXPECT_NE(coefficientContentHash((dir / "v.toml").string(), Variant::Resolved), h0);
  fs::remove_all(dir);
}

// Threads: the same numbers for 1, 2 and more threads than nodes. Window: the nodes covering
// [t_begin, t_end] and bitwise the same values there.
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
  DataProgramResult same = one;
  same.coefficients.assign(one.coefficients.begin() + 1, one.coefficients.begin() + 4);
  same.cascade_free.assign(one.cascade_free.begin() + 1, one.cascade_free.begin() + 4);
  same.cascade_locked.assign(one.cascade_locked.begin() + 1, one.cascade_locked.begin() + 4);
  same.diagnostics.assign(one.diagnostics.begin() + 1, one.diagnostics.begin() + 4);
  expectBitwiseEqual(same, part);
  w.t_begin = 20, w.t_end = 20;  // on a node: that node alone
  EXPECT_EQ(runDataProgram(v, Variant::Resolved, w).coefficients.size(), 1u);
}
