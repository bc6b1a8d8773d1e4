#pragma once
// Componentwise forward-error scale of a backward-stable solve of M a = f (Higham, Accuracy and
// Stability of Numerical Algorithms, Thm 7.4): (|M^-1| (|M| |a| + |f|))_i. M mixes units (rad, m),
// so its normwise condition (up to 1e7) says little; measured against a long-double solve, both
// the LU and the cascade stay below 1e-14 of this scale, so 1e-12 allows the cascade's ~100
// operations with margin.
#include "lvsim/model/mass_matrix.hpp"

namespace lvsim::test {

inline Vec9 solutionScale(const MassSystem& s, const Vec9& a) {
  return s.M.inverse().cwiseAbs() * (s.M.cwiseAbs() * a.cwiseAbs() + s.f.cwiseAbs());
}

}  // namespace lvsim::test
