#pragma once
// One-dimensional tables versus a strictly increasing abscissa (flight time, altitude, station).
#include <string>
#include <vector>

namespace lvsim {

enum class Interp { Linear, Cubic };  // Cubic: natural cubic spline (C2, no slope breaks at knots)

// y(x) from knots; outside [x.front(), x.back()] the end value is held (no extrapolation).
class Table1D {
 public:
  Table1D() = default;
  // Throws std::invalid_argument if sizes differ, fewer than 1 knot, x not strictly increasing,
  // or any value is not finite.
  Table1D(std::vector<double> x, std::vector<double> y, Interp interp = Interp::Linear);

  double operator()(double x) const;
  double derivative(double x) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  Interp interp() const { return interp_; }
  bool empty() const { return x_.empty(); }

 private:
  std::size_t segment(double x) const;  // i with x_[i] <= x < x_[i+1], clamped
  std::vector<double> x_, y_, d2_;      // d2_: spline second derivatives (Cubic only)
  Interp interp_ = Interp::Linear;
};

// Second derivatives of the natural cubic spline through (x, y); x strictly increasing.
std::vector<double> naturalSplineSecondDerivatives(const std::vector<double>& x,
                                                   const std::vector<double>& y);

// Checks strict monotonicity; returns the index of the first offending knot or -1.
long firstNonIncreasing(const std::vector<double>& x);

}  // namespace lvsim
