#include <gtest/gtest.h>

#include <cmath>

#include "lvsim/model/table.hpp"

using lvsim::Interp;
using lvsim::Table1D;

TEST(Table1D, LinearIsExactOnLines) {
  Table1D t({0, 1, 3}, {1, 3, 7});
  EXPECT_DOUBLE_EQ(t(0.5), 2.0);
  EXPECT_DOUBLE_EQ(t(2.0), 5.0);
  EXPECT_DOUBLE_EQ(t.derivative(2.0), 2.0);
  EXPECT_DOUBLE_EQ(t(-1), 1.0);  // end values held
  EXPECT_DOUBLE_EQ(t(9), 7.0);
}

TEST(Table1D, NaturalSplineReproducesCubicInteriorToSecondOrder) {
  // A natural spline reproduces a straight line exactly and converges at O(h^4) away from the ends.
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) { x.push_back(i * 0.05); y.push_back(std::sin(x.back())); }
  Table1D t(x, y, Interp::Cubic);
  EXPECT_NEAR(t(1.0123), std::sin(1.0123), 1e-6);
  EXPECT_NEAR(t.derivative(1.0123), std::cos(1.0123), 1e-5);
}

TEST(Table1D, RejectsBadInput) {
  EXPECT_THROW(Table1D({0, 0}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(Table1D({0, 1}, {1}), std::invalid_argument);
  EXPECT_THROW(Table1D({0, 1}, {1, NAN}), std::invalid_argument);
}
