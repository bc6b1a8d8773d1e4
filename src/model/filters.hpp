#pragma once
// Control filters and the gimbal actuator (seed Sec. 2 "Control", B.37-B.46; notes §6, E14, E15).
// Transfer functions are realised in the controllable (phase-variable) companion form, either as one
// section or as a cascade of the unit-DC-gain 1st/2nd-order factors the seed prints.
#include <Eigen/Dense>
#include <array>
#include <complex>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace lvsim {

// G(s) = gain * N(s)/D(s); coefficients in ascending powers of s, B.38-normalised (num[0] = den[0] = 1).
struct TransferFunction {
  std::vector<double> num{1.0}, den{1.0};
  double gain = 1.0;

  std::complex<double> eval(std::complex<double> s) const;
};

// Product of transfer functions (sections in series): polynomials multiplied, gains multiplied.
TransferFunction operator*(const TransferFunction& a, const TransferFunction& b);

// SISO state space: xdot = A x + B u, y = C x + D u.
struct StateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;

  Eigen::Index size() const { return A.rows(); }
};

// Companion form of notes §6: z = (e*, e*', ..., e*^(m-1)), zdot_{m-1} = (u - sum B_k z_k)/B_m,
// y = gain [sum (A_k - d B_k) z_k + d u], d = A_m/B_m only if n = m (E14), else 0.
// Throws std::invalid_argument if N or D is not B.38-normalised, B_m = 0, n > m or a value is not finite.
StateSpace realize(const TransferFunction& tf);

// first then second: the output of `first` drives `second`; states stacked (first, second).
StateSpace series(const StateSpace& first, const StateSpace& second);

// G(s) = C (sI - A)^-1 B + D at complex s; frequencyResponse is G(j omega).
std::complex<double> transferAt(const StateSpace& ss, std::complex<double> s);
std::complex<double> frequencyResponse(const StateSpace& ss, double omega);

// Trim state for a constant input u0: solves A x = -B u0 (A must be nonsingular).
Eigen::VectorXd steadyState(const StateSpace& ss, double u0);

// Unit-DC-gain factors; `what` names the parameters in error messages.
// Throw std::invalid_argument if omega <= 0, zeta < 0 or either is not finite.
std::vector<double> quadraticFactor(double zeta, double omega, const std::string& what);  // 1 + (2 zeta/omega) s + s^2/omega^2
std::vector<double> lagFactor(double omega, const std::string& what);                      // 1 + s/omega

// A filter as gain * product of B.38-normalised sections (each with gain 1).
struct Cascade {
  std::string name;
  std::vector<TransferFunction> sections;
  double gain = 1.0;

  TransferFunction product() const;   // the unfactored N/D with the gain
  StateSpace realizeFactored() const;  // series of section realisations, gain on the output
  StateSpace realizeCompanion() const; // one companion form of product() (badly scaled; for comparison)
};

// The seed's filter constants (Appendix A: zeta_1..zeta_8, omega_1..omega_9, omega_r1, omega_r2, omega_a;
// rad/s). NaN = not given; a factory throws if a constant it uses is missing or out of range.
struct FilterConstants {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  double zeta1 = unset, zeta2 = unset, zeta3 = unset, zeta4 = unset;
  double zeta5 = unset, zeta6 = unset, zeta7 = unset, zeta8 = unset;
  double omega1 = unset, omega2 = unset, omega3 = unset, omega4 = unset, omega5 = unset;
  double omega6 = unset, omega7 = unset, omega8 = unset, omega9 = unset;
  double omega_r1 = unset, omega_r2 = unset, omega_a = unset;
};

enum class NotchOption { A, B, C };

// Option 1 notch/roll-off F_N: A = [q1/q2][1/q3]; B = [q1/q3][q2/q4][1/l5]; C = [q1/q3][q2/q4][1/q5].
Cascade makeF_N(NotchOption option, const FilterConstants& c);
// Option 2 position filter F_pg = [q1/q3][l2/q4].
Cascade makeF_pg(const FilterConstants& c);
// Option 1 rate-gyro filter F_rg = l_r1/l_r2 (n = m: feed-through omega_r2/omega_r1).
Cascade makeF_rg1(const FilterConstants& c);
// Option 2 rate-gyro filter F_rg = [q5/q7][q6/q8][1/l9].
Cascade makeF_rg2(const FilterConstants& c);
// Accelerometer filter F_a = 1/l_a.
Cascade makeF_a(const FilterConstants& c);

// Actuator A(s) = 3.3e3 (s^2 + 5.35 s + 2547) / ((s^2 + 29.9 s + 1188)(s^2 + 135 s + 7090)).
constexpr double actuatorK_A = 3.3e3 * 2547.0 / (1188.0 * 7090.0);  // DC gain 0.997884 (E15)
// K_A [(s^2 + 5.35 s + 2547)/2547]/[(s^2 + 29.9 s + 1188)/1188] [7090/(s^2 + 135 s + 7090)].
Cascade makeActuator();

// A realisation evaluated in the RHS without allocation: the caller owns the state arrays. The
// blocks are small (1-6 states), so A and B are kept in fixed-size arrays and the product is a
// plain loop: a dynamic-size Eigen product cost more in dispatch than in arithmetic. The loop sums
// in Eigen's order (from 0, over the columns in turn, then + B u), so the same values.
class LinearBlock {
 public:
  static constexpr int kMaxStates = 8;

  LinearBlock() = default;
  // Throws std::invalid_argument if the realisation has more than kMaxStates states.
  explicit LinearBlock(StateSpace ss);

  Eigen::Index size() const { return n_; }
  const StateSpace& stateSpace() const { return ss_; }

  // xdot = A x + B u; x and xdot point to size() doubles and must not overlap.
  void derivative(const double* x, double u, double* xdot) const { dispatch([&](auto n) { derivativeN<decltype(n)::value>(x, u, xdot); }); }
  // y = C x + D u. C x is summed in the order of Eigen's vectorised dot product on SSE2 (the
  // previous c.dot(x)): pairs (c_k x_k, c_k+1 x_k+1) summed lane-wise in two accumulators over
  // blocks of 4, the accumulators added, a last pair, the two lanes, then the odd element.
  double output(const double* x, double u) const {
    double y = 0.0;
    dispatch([&](auto n) { y = dotN<decltype(n)::value>(x); });
    return y + ss_.D * u;
  }

 private:
  StateSpace ss_;
  int n_ = 0;
  std::array<double, kMaxStates * kMaxStates> a_{};  // A row-major, row stride kMaxStates
  std::array<double, kMaxStates> b_{};
  std::array<double, kMaxStates> c_{};

  // f(std::integral_constant<int, size()>): the loops below with a compile-time size, unrolled.
  // Always inlined into the caller: as a call of its own (GCC's choice at -O2) the call and the
  // switch cost as much as a 4-state product (about 30 instructions per call, 4 calls per RHS).
  template <class F>
  [[gnu::always_inline]] void dispatch(F&& f) const {
    switch (n_) {
      case 1: return f(std::integral_constant<int, 1>{});
      case 2: return f(std::integral_constant<int, 2>{});
      case 3: return f(std::integral_constant<int, 3>{});
      case 4: return f(std::integral_constant<int, 4>{});
      case 5: return f(std::integral_constant<int, 5>{});
      case 6: return f(std::integral_constant<int, 6>{});
      case 7: return f(std::integral_constant<int, 7>{});
      case 8: return f(std::integral_constant<int, 8>{});
      default: return f(std::integral_constant<int, 0>{});
    }
  }
  template <int N>
  void derivativeN(const double* x, double u, double* xdot) const {
    for (int i = 0; i < N; ++i) {
      const double* a = &a_[static_cast<std::size_t>(i * kMaxStates)];
      double s = 0.0;
      for (int j = 0; j < N; ++j) s += a[j] * x[j];
      xdot[i] = s + b_[static_cast<std::size_t>(i)] * u;
    }
  }
  template <int N>
  double dotN(const double* x) const {
    if constexpr (N == 0) {
      return 0.0;
    } else if constexpr (N == 1) {
      return c_[0] * x[0];
    } else {
      double p[N];
      for (int k = 0; k < N; ++k) p[k] = c_[static_cast<std::size_t>(k)] * x[k];
      constexpr int end2 = N / 4 * 4, end = N / 2 * 2;
      double a0 = p[0], a1 = p[1];
      if constexpr (N >= 4) {
        double b0 = p[2], b1 = p[3];
        for (int k = 4; k < end2; k += 4) a0 += p[k], a1 += p[k + 1], b0 += p[k + 2], b1 += p[k + 3];
        a0 += b0, a1 += b1;
        if constexpr (end > end2) a0 += p[end2], a1 += p[end2 + 1];
      }
      double s = a0 + a1;
      for (int k = end; k < N; ++k) s += p[k];
      return s;
    }
  }
};

}  // namespace lvsim
