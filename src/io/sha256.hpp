#pragma once
// SHA-256 (FIPS 180-4), plain and portable: the digests of input files in provenance and in the
// coefficient file's content hash. Incremental, so a caller hashes framed parts without joining
// them into one copy.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace lvsim {

class Sha256 {
 public:
  Sha256();
  Sha256& update(const void* data, std::size_t n);
  Sha256& update(const std::string& s) { return update(s.data(), s.size()); }
  // 64 lowercase hex digits of everything given so far; the object is spent afterwards.
  std::string hexDigest();

 private:
  void compress(const unsigned char* block);
  std::array<std::uint32_t, 8> h_;
  std::array<unsigned char, 64> buf_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

// SHA-256 of `data` as 64 lowercase hex digits.
std::string sha256Hex(const std::string& data);

}  // namespace lvsim
