#pragma once
// SHA-256 (FIPS 180-4) of byte strings, for content hashes of input files (coefficient files record
// the hash of everything they were computed from; a run checks it against its case's vehicle).
#include <cstdint>
#include <string>

namespace lvsim {

class Sha256 {
 public:
  Sha256();
  void update(const std::string& bytes);
  std::string hexDigest();  // 64 lowercase hex digits; the object accepts no more input afterwards

 private:
  void block(const unsigned char* p);
  std::uint32_t m_h[8];
  unsigned char m_buf[64];
  std::size_t m_fill = 0;
  std::uint64_t m_bits = 0;
};

}  // namespace lvsim
