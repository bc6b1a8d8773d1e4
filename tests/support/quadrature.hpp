#pragma once
// Composite 4-point Gauss-Legendre quadrature for test reference integrals (exact to degree 7
// on each of the n pieces; smooth integrands: error far below 1e-13).
#include <functional>

namespace lvsim::test {

inline double gauss(const std::function<double(double)>& f, double a, double b, int n) {
  const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  double sum = 0;
  for (int e = 0; e < n; ++e) {
    const double lo = a + (b - a) * e / n, hi = a + (b - a) * (e + 1) / n, c = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
    for (int q = 0; q < 4; ++q) sum += r * gw[q] * f(c + r * gx[q]);
  }
  return sum;
}

}  // namespace lvsim::test
