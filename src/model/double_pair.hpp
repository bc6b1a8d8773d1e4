#pragma once
// Two doubles as one GCC/Clang vector (packed SSE2 on x86-64): +, -, * act lane by lane with the
// same IEEE operations as on each double alone, so a loop over pairs gives the same values as
// the loop over elements. For the hot element-wise loops that GCC leaves scalar at -O2 (its
// vectoriser's cost model there allows no remainder loop): RKG's Gill stage, the coefficient
// interpolation. Loads and stores go through memcpy (any alignment, any trivially copyable bytes).
#include <cstring>

namespace lvsim {

using DoublePair = double __attribute__((vector_size(2 * sizeof(double))));

inline DoublePair loadPair(const void* p) {
  DoublePair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void storePair(void* p, DoublePair v) { std::memcpy(p, &v, sizeof v); }

}  // namespace lvsim
