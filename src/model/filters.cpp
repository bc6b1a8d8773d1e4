#include "lvsim/model/filters.hpp"

#include "lvsim/model/format.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lvsim {
namespace {

std::vector<double> polyMul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> p(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) p[i + j] += a[i] * b[j];
  return p;
}

std::complex<double> horner(const std::vector<double>& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (auto k = p.size(); k-- > 0;) v = v * s + p[k];
  return v;
}

std::string num(double v) { return formatNumber(v, 9); }

void checkPolynomial(const std::vector<double>& p, const char* which) {
  if (p.empty()) throw std::invalid_argument(std::string("realize: ") + which + " has no coefficients");
  for (double v : p)
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("realize: ") + which + " coefficient " + num(v) +
                                  " is not finite");
  if (p[0] != 1.0)
    throw std::invalid_argument(std::string("realize: ") + which + "(0) = " + num(p[0]) +
                                " but B.38 requires 1 (carry the gain in TransferFunction::gain)");
}

void checkOmega(double omega, const std::string& what) {
  if (!(std::isfinite(omega) && omega > 0))
    throw std::invalid_argument(what + ": omega = " + num(omega) + " rad/s must be finite and > 0");
}

TransferFunction section(std::vector<double> n, std::vector<double> d) {
  return TransferFunction{std::move(n), std::move(d), 1.0};
}

// Names a constant of the filter for error messages, e.g. "F_N Option A: zeta1/omega1".
std::string label(const std::string& filter, const std::string& params) { return filter + ": " + params; }

std::vector<double> q(const std::string& filter, double zeta, double omega, int k) {
  const std::string i = std::to_string(k);
  return quadraticFactor(zeta, omega, label(filter, "zeta" + i + "/omega" + i));
}

std::vector<double> l(const std::string& filter, double omega, const std::string& name) {
  return lagFactor(omega, label(filter, name));
}

}  // namespace

std::complex<double> TransferFunction::eval(std::complex<double> s) const {
  return gain * horner(num, s) / horner(den, s);
}

TransferFunction operator*(const TransferFunction& a, const TransferFunction& b) {
  return TransferFunction{polyMul(a.num, b.num), polyMul(a.den, b.den), a.gain * b.gain};
}

LinearBlock::LinearBlock(StateSpace ss) : ss_(std::move(ss)), n_(static_cast<int>(ss_.size())) {
  if (n_ > kMaxStates)
    throw std::invalid_argument("LinearBlock: " + std::to_string(n_) + " states, at most " +
                                std::to_string(kMaxStates));
  for (int i = 0; i < n_; ++i) {
    b_[static_cast<std::size_t>(i)] = ss_.B(i), c_[static_cast<std::size_t>(i)] = ss_.C(i);
    for (int j = 0; j < n_; ++j) a_[static_cast<std::size_t>(i * kMaxStates + j)] = ss_.A(i, j);
  }
}

StateSpace realize(const TransferFunction& tf) {
  checkPolynomial(tf.num, "N");
  checkPolynomial(tf.den, "D");
  if (!std::isfinite(tf.gain)) throw std::invalid_argument("realize: gain " + num(tf.gain) + " is not finite");
  const std::size_t n = tf.num.size() - 1, m = tf.den.size() - 1;
  if (tf.den[m] == 0.0)
    throw std::invalid_argument("realize: leading denominator coefficient B_" + std::to_string(m) + " is 0");
  if (n > m)
    throw std::invalid_argument("realize: numerator order n = " + std::to_string(n) +
                                " exceeds denominator order m = " + std::to_string(m) + " (improper)");
  const double Bm = tf.den[m];
  const double d = (n == m) ? tf.num[m] / Bm : 0.0;  // E14: feed-through only for n = m
  const auto M = static_cast<Eigen::Index>(m);
  StateSpace ss{Eigen::MatrixXd::Zero(M, M), Eigen::VectorXd::Zero(M), Eigen::RowVectorXd::Zero(M), 0.0};
  for (Eigen::Index k = 0; k + 1 < M; ++k) ss.A(k, k + 1) = 1.0;
  for (Eigen::Index k = 0; k < M; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    ss.A(M - 1, k) = -tf.den[uk] / Bm;
    const double Ak = uk <= n ? tf.num[uk] : 0.0;
    ss.C(k) = tf.gain * (Ak - d * tf.den[uk]);
  }
  if (M > 0) ss.B(M - 1) = 1.0 / Bm;
  ss.D = tf.gain * d;
  return ss;
}

StateSpace series(const StateSpace& first, const StateSpace& second) {
  const Eigen::Index n1 = first.size(), n2 = second.size();
  StateSpace ss{Eigen::MatrixXd::Zero(n1 + n2, n1 + n2), Eigen::VectorXd(n1 + n2),
                Eigen::RowVectorXd(n1 + n2), second.D * first.D};
  ss.A.topLeftCorner(n1, n1) = first.A;
  ss.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  ss.A.bottomRightCorner(n2, n2) = second.A;
  ss.B << first.B, second.B * first.D;
  ss.C << second.D * first.C, second.C;
  return ss;
}

std::complex<double> transferAt(const StateSpace& ss, std::complex<double> s) {
  if (ss.size() == 0) return ss.D;
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(ss.size(), ss.size()) - ss.A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(ss.B.cast<std::complex<double>>());
  return (ss.C.cast<std::complex<double>>() * x)(0) + ss.D;
}

std::complex<double> frequencyResponse(const StateSpace& ss, double omega) {
  return transferAt(ss, std::complex<double>(0.0, omega));
}

Eigen::VectorXd steadyState(const StateSpace& ss, double u0) {
  if (ss.size() == 0) return Eigen::VectorXd();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ss.A);
  if (!lu.isInvertible()) throw std::invalid_argument("steadyState: A is singular (a pole at s = 0)");
  return lu.solve(-ss.B * u0);
}

std::vector<double> quadraticFactor(double zeta, double omega, const std::string& what) {
  checkOmega(omega, what);
  if (!(std::isfinite(zeta) && zeta >= 0))
    throw std::invalid_argument(what + ": zeta = " + num(zeta) + " must be finite and >= 0");
  return {1.0, 2.0 * zeta / omega, 1.0 / (omega * omega)};
}

std::vector<double> lagFactor(double omega, const std::string& what) {
  checkOmega(omega, what);
  return {1.0, 1.0 / omega};
}

TransferFunction Cascade::product() const {
  TransferFunction p{{1.0}, {1.0}, gain};
  for (const auto& s : sections) p = p * s;
  return p;
}

StateSpace Cascade::realizeFactored() const {
  StateSpace ss{Eigen::MatrixXd(0, 0), Eigen::VectorXd(0), Eigen::RowVectorXd(0), 1.0};
  for (const auto& s : sections) ss = series(ss, realize(s));
  ss.C *= gain;
  ss.D *= gain;
  return ss;
}

StateSpace Cascade::realizeCompanion() const { return realize(product()); }

Cascade makeF_N(NotchOption option, const FilterConstants& c) {
  switch (option) {
    case NotchOption::A: {
      const std::string f = "F_N Option A";
      return {f, {section(q(f, c.zeta1, c.omega1, 1), q(f, c.zeta2, c.omega2, 2)),
                  section({1.0}, q(f, c.zeta3, c.omega3, 3))}, 1.0};
    }
    case NotchOption::B: {
      const std::string f = "F_N Option B";
      return {f, {section(q(f, c.zeta1, c.omega1, 1), q(f, c.zeta3, c.omega3, 3)),
                  section(q(f, c.zeta2, c.omega2, 2), q(f, c.zeta4, c.omega4, 4)),
                  section({1.0}, l(f, c.omega5, "omega5"))}, 1.0};
    }
    case NotchOption::C: {
      const std::string f = "F_N Option C";
      return {f, {section(q(f, c.zeta1, c.omega1, 1), q(f, c.zeta3, c.omega3, 3)),
                  section(q(f, c.zeta2, c.omega2, 2), q(f, c.zeta4, c.omega4, 4)),
                  section({1.0}, q(f, c.zeta5, c.omega5, 5))}, 1.0};
    }
  }
  throw std::invalid_argument("makeF_N: unknown notch option");
}

Cascade makeF_pg(const FilterConstants& c) {
  const std::string f = "F_pg";
  return {f, {section(q(f, c.zeta1, c.omega1, 1), q(f, c.zeta3, c.omega3, 3)),
              section(l(f, c.omega2, "omega2"), q(f, c.zeta4, c.omega4, 4))}, 1.0};
}

Cascade makeF_rg1(const FilterConstants& c) {
  const std::string f = "F_rg Option 1";
  return {f, {section(l(f, c.omega_r1, "omega_r1"), l(f, c.omega_r2, "omega_r2"))}, 1.0};
}

Cascade makeF_rg2(const FilterConstants& c) {
  const std::string f = "F_rg Option 2";
  return {f, {section(q(f, c.zeta5, c.omega5, 5), q(f, c.zeta7, c.omega7, 7)),
              section(q(f, c.zeta6, c.omega6, 6), q(f, c.zeta8, c.omega8, 8)),
              section({1.0}, l(f, c.omega9, "omega9"))}, 1.0};
}

Cascade makeF_a(const FilterConstants& c) {
  return {"F_a", {section({1.0}, l("F_a", c.omega_a, "omega_a"))}, 1.0};
}

Cascade makeActuator() {
  return {"actuator",
          {section({1.0, 5.35 / 2547.0, 1.0 / 2547.0}, {1.0, 29.9 / 1188.0, 1.0 / 1188.0}),
           section({1.0}, {1.0, 135.0 / 7090.0, 1.0 / 7090.0})},
          actuatorK_A};
}

}  // namespace lvsim
