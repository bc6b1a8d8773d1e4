#include "lvsim/model/table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lvsim {

long firstNonIncreasing(const std::vector<double>& x) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) return static_cast<long>(i);
  return -1;
}

std::vector<double> naturalSplineSecondDerivatives(const std::vector<double>& x,
                                                   const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> d2(n, 0.0);
  if (n < 3) return d2;
  // Thomas algorithm on the tridiagonal system for the interior second derivatives.
  std::vector<double> c(n, 0.0), r(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
    const double rhs = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    r[i] = (rhs - a * r[i - 1]) / denom;
  }
  for (std::size_t i = n - 2; i >= 1; --i) d2[i] = r[i] - c[i] * d2[i + 1];
  return d2;
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y, Interp interp)
    : x_(std::move(x)), y_(std::move(y)), interp_(interp) {
  if (x_.size() != y_.size())
    throw std::invalid_argument("abscissa and values differ in length (" + std::to_string(x_.size()) +
                                " vs " + std::to_string(y_.size()) + ")");
  if (x_.empty()) throw std::invalid_argument("table has no knots");
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]))
      throw std::invalid_argument("non-finite value at knot " + std::to_string(i + 1));
  if (long i = firstNonIncreasing(x_); i >= 0)
    throw std::invalid_argument("abscissa not strictly increasing at knot " + std::to_string(i + 1));
  if (interp_ == Interp::Cubic) d2_ = naturalSplineSecondDerivatives(x_, y_);
}

std::size_t Table1D::segment(double x) const {
  auto it = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t i = it == x_.begin() ? 0 : static_cast<std::size_t>(it - x_.begin()) - 1;
  return std::min(i, x_.size() - 2);
}

double Table1D::operator()(double x) const {
  if (x_.size() == 1 || x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const std::size_t i = segment(x);
  const double h = x_[i + 1] - x_[i];
  const double b = (x - x_[i]) / h, a = 1.0 - b;
  double y = a * y_[i] + b * y_[i + 1];
  if (interp_ == Interp::Cubic) y += ((a * a * a - a) * d2_[i] + (b * b * b - b) * d2_[i + 1]) * h * h / 6.0;
  return y;
}

double Table1D::derivative(double x) const {
  if (x_.size() == 1 || x < x_.front() || x > x_.back()) return 0.0;
  const std::size_t i = segment(x);
  const double h = x_[i + 1] - x_[i];
  double d = (y_[i + 1] - y_[i]) / h;
  if (interp_ == Interp::Cubic) {
    const double b = (x - x_[i]) / h, a = 1.0 - b;
    d += (-(3 * a * a - 1) * d2_[i] + (3 * b * b - 1) * d2_[i + 1]) * h / 6.0;
  }
  return d;
}

}  // namespace lvsim
