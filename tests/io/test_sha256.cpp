// SHA-256 (io/sha256.hpp) against known answers, on each block function (the portable one and, on
// a CPU that has them, the SHA extensions): FIPS 180-4's examples (NIST CSVS "abc" and the
// two-block message), the padding boundaries (55 bytes: length fits the block; 56: it does not; 64:
// a whole block of data), and a 1 MiB + 3 input; the expected digests are those of coreutils
// sha256sum, an independent implementation. The incremental API must give the same digest however
// the input is split. Then the two block functions against each other on random inputs.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "lvsim/io/sha256.hpp"

namespace lvsim {
namespace {

using Engine = Sha256::Engine;

// 1 MiB + 3 bytes, byte i = (7 i + i / 251) mod 256: not periodic in the block length.
std::string bigInput() {
  std::string s((1u << 20) + 3, '\0');
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<char>((i * 7 + i / 251) % 256);
  return s;
}

std::string randomBytes(std::mt19937& rng, std::size_t n) {
  std::uniform_int_distribution<int> byte(0, 255);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(byte(rng));
  return s;
}

class Sha256Engine : public testing::TestWithParam<Engine> {
 protected:
  void SetUp() override {
    if (GetParam() == Engine::ShaExtensions && !Sha256::hasShaExtensions())
      GTEST_SKIP() << "this CPU has no SHA extensions";
  }
  std::string hex(const std::string& data) const { return Sha256(GetParam()).update(data).hexDigest(); }
};

TEST_P(Sha256Engine, FipsExamples) {
  EXPECT_EQ(hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_P(Sha256Engine, PaddingBoundaries) {
  EXPECT_EQ(hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  EXPECT_EQ(hex(std::string(63, 'a')), "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
  EXPECT_EQ(hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
  EXPECT_EQ(hex(std::string(65, 'a')), "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0");
}

TEST_P(Sha256Engine, OneMebibyteAsSha256sum) {
  EXPECT_EQ(hex(bigInput()), "1eb92911c51f33959c6e582d767d6dbc6c933130291f3bf6ecc7ff93842ba6f5");
}

TEST_P(Sha256Engine, SplitAnywhereSameDigest) {
  const std::string s = bigInput().substr(0, 1000);
  const std::string whole = hex(s);
  for (std::size_t cut : {0, 1, 55, 56, 63, 64, 65, 127, 128, 999, 1000}) {
    Sha256 h(GetParam());
    h.update(s.substr(0, cut)).update(s.substr(cut));
    EXPECT_EQ(h.hexDigest(), whole) << "cut at " << cut;
  }
  Sha256 bytewise(GetParam());
  for (char c : s) bytewise.update(&c, 1);
  EXPECT_EQ(bytewise.hexDigest(), whole);
}

INSTANTIATE_TEST_SUITE_P(Sha256, Sha256Engine, testing::Values(Engine::Portable, Engine::ShaExtensions),
                         [](const testing::TestParamInfo<Engine>& p) {
                           return p.param == Engine::Portable ? "Portable" : "ShaExtensions";
                         });

// The default (and sha256Hex's) is the SHA extensions exactly when the CPU has them; asking for
// them without is an error.
TEST(Sha256, BestEngineFollowsTheCpu) {
  EXPECT_EQ(Sha256::best(), Sha256::hasShaExtensions() ? Engine::ShaExtensions : Engine::Portable);
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  if (!Sha256::hasShaExtensions()) {
    EXPECT_THROW((void)Sha256(Engine::ShaExtensions), std::invalid_argument);
  }
}

class Sha256Engines : public testing::Test {
 protected:
  void SetUp() override {
    if (!Sha256::hasShaExtensions()) GTEST_SKIP() << "this CPU has no SHA extensions";
  }
};

// Every length 0..300 (all the padding cases, up to four whole blocks and a partial one), each
// given in two random parts, so the buffered and the straight-from-input paths both run.
TEST_F(Sha256Engines, AgreeOnRandomShortInputs) {
  std::mt19937 rng(20261217);
  for (std::size_t n = 0; n <= 300; ++n) {
    const std::string s = randomBytes(rng, n);
    const std::size_t cut = std::uniform_int_distribution<std::size_t>(0, n)(rng);
    Sha256 portable(Engine::Portable), extensions(Engine::ShaExtensions);
    portable.update(s.substr(0, cut)).update(s.substr(cut));
    extensions.update(s.substr(0, cut)).update(s.substr(cut));
    EXPECT_EQ(extensions.hexDigest(), portable.hexDigest()) << "length " << n << ", cut at " << cut;
  }
}

// 5 MiB + 13 random bytes: tens of thousands of consecutive blocks in one call.
TEST_F(Sha256Engines, AgreeOnMegabytes) {
  std::mt19937 rng(9);
  const std::string s = randomBytes(rng, (5u << 20) + 13);
  EXPECT_EQ(Sha256(Engine::ShaExtensions).update(s).hexDigest(), Sha256(Engine::Portable).update(s).hexDigest());
}

}  // namespace
}  // namespace lvsim
