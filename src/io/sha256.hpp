#pragma once
// SHA-256 (FIPS 180-4): the digests of input files in provenance and in the coefficient file's
// content hash. Incremental, so a caller hashes framed parts without joining them into one copy.
// The block function is the CPU's SHA extensions where it has them (x86-64 SHA-NI, chosen once at
// run time), else portable code; both give the same digests.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace lvsim {

class Sha256 {
 public:
  // The block function. Callers use the default (the best this CPU has); the tests name each one
  // to check both against the same known answers and against each other.
  enum class Engine { Portable, ShaExtensions };
  // ShaExtensions when this CPU has them (CPUID leaf 7 EBX bit 29, with SSSE3 and SSE4.1).
  static bool hasShaExtensions();
  static Engine best() { return hasShaExtensions() ? Engine::ShaExtensions : Engine::Portable; }

  // Throws std::invalid_argument for ShaExtensions on a CPU without them.
  explicit Sha256(Engine engine = best());
  Sha256& update(const void* data, std::size_t n);
  Sha256& update(const std::string& s) { return update(s.data(), s.size()); }
  // 64 lowercase hex digits of everything given so far; the object is spent afterwards.
  std::string hexDigest();

 private:
  // Compresses `count` consecutive 64-byte blocks into the state h.
  using Compress = void (*)(std::uint32_t* h, const unsigned char* blocks, std::size_t count);
  Compress compress_;
  std::array<std::uint32_t, 8> h_;
  std::array<unsigned char, 64> buf_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

// SHA-256 of `data` as 64 lowercase hex digits.
std::string sha256Hex(const std::string& data);

}  // namespace lvsim
