#include "lvsim/io/sha256.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LVSIM_SHA256_X86 1
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace lvsim {

namespace {

alignas(16) constexpr std::uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

inline std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

inline std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// One round (FIPS 180-4 §6.2.2 step 3) on named variables: the caller rotates the roles of a..h
// instead of moving eight words per round.
#define LVSIM_SHA256_ROUND(a, b, c, d, e, f, g, h, i)                                      \
  do {                                                                                     \
    const std::uint32_t t1 = h + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) +                \
                             ((e & f) ^ (~e & g)) + kRound[i] + w[i];                      \
    const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c)); \
    d += t1;                                                                               \
    h = t1 + t2;                                                                           \
  } while (0)

// FIPS 180-4 §6.2.2 on `count` blocks, in plain C++.
void compressPortable(std::uint32_t* hs, const unsigned char* block, std::size_t count) {
  for (; count > 0; --count, block += 64) {
    std::uint32_t w[64];
    for (int i = 0; i < 16; ++i) w[i] = bigEndian32(block + 4 * i);
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::uint32_t a = hs[0], b = hs[1], c = hs[2], d = hs[3], e = hs[4], f = hs[5], g = hs[6], h = hs[7];
    for (int i = 0; i < 64; i += 8) {
      LVSIM_SHA256_ROUND(a, b, c, d, e, f, g, h, i);
      LVSIM_SHA256_ROUND(h, a, b, c, d, e, f, g, i + 1);
      LVSIM_SHA256_ROUND(g, h, a, b, c, d, e, f, i + 2);
      LVSIM_SHA256_ROUND(f, g, h, a, b, c, d, e, i + 3);
      LVSIM_SHA256_ROUND(e, f, g, h, a, b, c, d, i + 4);
      LVSIM_SHA256_ROUND(d, e, f, g, h, a, b, c, i + 5);
      LVSIM_SHA256_ROUND(c, d, e, f, g, h, a, b, i + 6);
      LVSIM_SHA256_ROUND(b, c, d, e, f, g, h, a, i + 7);
    }
    hs[0] += a, hs[1] += b, hs[2] += c, hs[3] += d, hs[4] += e, hs[5] += f, hs[6] += g, hs[7] += h;
  }
}

#undef LVSIM_SHA256_ROUND

#ifdef LVSIM_SHA256_X86
// The same on the SHA extensions (Intel, "New Instructions Supporting the Secure Hash Algorithm on
// Intel Architecture Processors", 2013). sha256rnds2 does two rounds on the state held as the
// word pairs ABEF and CDGH, taking W[t] + K[t] from the low half of its third operand;
// sha256msg1/msg2 with an alignr give the next four schedule words from the previous sixteen.
// Compiled for "sha,sse4.1" alone, so the rest of the build stays baseline x86-64; called only
// when hasShaExtensions().
#define LVSIM_SHA_TARGET __attribute__((target("sha,sse4.1")))

// Rounds 4q .. 4q + 3, given w = W[4q .. 4q + 3].
LVSIM_SHA_TARGET inline void fourRounds(__m128i& abef, __m128i& cdgh, __m128i w, int q) {
  const __m128i wk = _mm_add_epi32(w, _mm_load_si128(reinterpret_cast<const __m128i*>(kRound + 4 * q)));
  cdgh = _mm_sha256rnds2_epu32(cdgh, abef, wk);
  abef = _mm_sha256rnds2_epu32(abef, cdgh, _mm_shuffle_epi32(wk, 0x0E));
}

// W[t .. t + 3] from w16 = W[t-16 ..], w12 = W[t-12 ..], w8 = W[t-8 ..], w4 = W[t-4 ..]:
// W[t] = s1(W[t-2]) + W[t-7] + s0(W[t-15]) + W[t-16].
LVSIM_SHA_TARGET inline __m128i nextFour(__m128i w16, __m128i w12, __m128i w8, __m128i w4) {
  const __m128i w7 = _mm_alignr_epi8(w4, w8, 4);
  return _mm_sha256msg2_epu32(_mm_add_epi32(_mm_sha256msg1_epu32(w16, w12), w7), w4);
}

LVSIM_SHA_TARGET void compressShaExtensions(std::uint32_t* hs, const unsigned char* block, std::size_t count) {
  const __m128i big_endian = _mm_set_epi64x(0x0c0d0e0f08090a0bLL, 0x0405060700010203LL);
  const auto load = [](const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); };
  // hs = A..H (A in the lowest lane) -> the pairs ABEF and CDGH (A, C in the highest lane).
  const __m128i cdab = _mm_shuffle_epi32(load(hs), 0xB1);
  const __m128i efgh = _mm_shuffle_epi32(load(hs + 4), 0x1B);
  __m128i abef = _mm_alignr_epi8(cdab, efgh, 8);
  __m128i cdgh = _mm_blend_epi16(efgh, cdab, 0xF0);
  for (; count > 0; --count, block += 64) {
    const __m128i abef_in = abef, cdgh_in = cdgh;
    __m128i w0 = _mm_shuffle_epi8(load(block), big_endian);
    __m128i w1 = _mm_shuffle_epi8(load(block + 16), big_endian);
    __m128i w2 = _mm_shuffle_epi8(load(block + 32), big_endian);
    __m128i w3 = _mm_shuffle_epi8(load(block + 48), big_endian);
    fourRounds(abef, cdgh, w0, 0), fourRounds(abef, cdgh, w1, 1);
    fourRounds(abef, cdgh, w2, 2), fourRounds(abef, cdgh, w3, 3);
    for (int q = 4; q < 16; q += 4) {  // the schedule in place: w0..w3 always hold the last 16 words
      w0 = nextFour(w0, w1, w2, w3), fourRounds(abef, cdgh, w0, q);
      w1 = nextFour(w1, w2, w3, w0), fourRounds(abef, cdgh, w1, q + 1);
      w2 = nextFour(w2, w3, w0, w1), fourRounds(abef, cdgh, w2, q + 2);
      w3 = nextFour(w3, w0, w1, w2), fourRounds(abef, cdgh, w3, q + 3);
    }
    abef = _mm_add_epi32(abef, abef_in);
    cdgh = _mm_add_epi32(cdgh, cdgh_in);
  }
  const __m128i feba = _mm_shuffle_epi32(abef, 0x1B);
  const __m128i dchg = _mm_shuffle_epi32(cdgh, 0xB1);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(hs), _mm_blend_epi16(feba, dchg, 0xF0));   // ABCD
  _mm_storeu_si128(reinterpret_cast<__m128i*>(hs + 4), _mm_alignr_epi8(dchg, feba, 8));  // EFGH
}

#undef LVSIM_SHA_TARGET

bool cpuHasShaExtensions() {
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return false;
  const bool ssse3_sse41 = (ecx & bit_SSSE3) && (ecx & bit_SSE4_1);
  if (!__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx)) return false;
  return ssse3_sse41 && (ebx & bit_SHA);
}
#endif

}  // namespace

bool Sha256::hasShaExtensions() {
#ifdef LVSIM_SHA256_X86
  static const bool has = cpuHasShaExtensions();  // CPUID once per process
  return has;
#else
  return false;
#endif
}

Sha256::Sha256(Engine engine)
    : compress_(compressPortable),
      h_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19} {
  if (engine == Engine::ShaExtensions) {
    if (!hasShaExtensions()) throw std::invalid_argument("Sha256: this CPU has no SHA extensions");
#ifdef LVSIM_SHA256_X86
    compress_ = compressShaExtensions;
#endif
  }
}

Sha256& Sha256::update(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  length_ += n;
  if (buffered_ > 0) {
    const std::size_t take = std::min(n, buf_.size() - buffered_);
    std::memcpy(buf_.data() + buffered_, p, take);
    buffered_ += take, p += take, n -= take;
    if (buffered_ < buf_.size()) return *this;
    compress_(h_.data(), buf_.data(), 1);
    buffered_ = 0;
  }
  if (const std::size_t whole = n / 64; whole > 0) {  // whole blocks straight from the input, in one call
    compress_(h_.data(), p, whole);
    p += 64 * whole, n -= 64 * whole;
  }
  std::memcpy(buf_.data(), p, n);
  buffered_ = n;
  return *this;
}

std::string Sha256::hexDigest() {
  // Padding (FIPS 180-4 §5.1.1): 0x80, zeros to 56 mod 64, the bit length big-endian.
  const std::uint64_t bits = length_ * 8;
  unsigned char pad[72] = {0x80};
  const std::size_t zeros = (buffered_ < 56 ? 56 : 120) - buffered_;
  for (int i = 0; i < 8; ++i) pad[zeros + i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
  update(pad, zeros + 8);
  static const char hex[] = "0123456789abcdef";
  std::string out(64, '0');
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 8; ++k) out[8 * i + k] = hex[(h_[i] >> (28 - 4 * k)) & 0xf];
  return out;
}

std::string sha256Hex(const std::string& data) { return Sha256().update(data).hexDigest(); }

}  // namespace lvsim
