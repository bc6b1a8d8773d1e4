#pragma once
// Small HybridOde fixtures with closed-form solutions for the integrator tests (Drake's
// test_utilities style). Each counts its callback evaluations so that the solver statistics can be
// checked against what the model actually saw.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"

namespace lvsim::test {

class CountedOde : public HybridOde {
 public:
  long n_rhs = 0, n_jac = 0, n_witness = 0;
};

// y_i' = -k_i(t) y_i, with every rate switching from k_i to k2_i at t_b (a breakpoint; t_b = inf:
// no switch). Closed form y_i = y_i(0) exp(-k_i min(t, t_b) - k2_i max(t - t_b, 0)).
class ExponentialDecay : public CountedOde {
 public:
  explicit ExponentialDecay(std::vector<double> k, std::vector<double> k2 = {},
                            double t_b = std::numeric_limits<double>::infinity())
      : k_(std::move(k)), k2_(k2.empty() ? k_ : std::move(k2)), t_b_(t_b) {}
  int size() const override { return static_cast<int>(k_.size()); }
  double rate(int i, double t) const { return t < t_b_ ? k_[i] : k2_[i]; }
  void rhs(double t, const double* y, double* ydot) override {
    ++n_rhs;
    for (int i = 0; i < size(); ++i) ydot[i] = -rate(i, t) * y[i];
  }
  bool hasJacobian() const override { return true; }
  void jacobian(double t, const double*, Eigen::MatrixXd& J) override {
    ++n_jac;
    J.setZero();
    for (int i = 0; i < size(); ++i) J(i, i) = -rate(i, t);
  }
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> jacobianPattern() const override {
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> P(size(), size());
    P.setConstant(false);
    P.diagonal().setConstant(true);
    return P;
  }
  std::vector<double> breakpoints(double t0, double t1) const override {
    if (t_b_ > t0 && t_b_ <= t1) return {t_b_};
    return {};
  }
  Eigen::VectorXd exact(double t, const Eigen::VectorXd& y0) const {
    Eigen::VectorXd y(size());
    for (int i = 0; i < size(); ++i) {
      y(i) = y0(i) * std::exp(-k_[i] * std::min(t, t_b_) - k2_[i] * std::max(t - t_b_, 0.0));
    }
    return y;
  }
  std::vector<std::string> stateNames() const override {
    std::vector<std::string> n;
    for (int i = 0; i < size(); ++i) n.push_back("y" + std::to_string(i));
    return n;
  }

 private:
  std::vector<double> k_, k2_;
  double t_b_;
};

// x' = v, v' = -omega^2 x. Closed form from (x0, v0): x0 cos wt + v0/w sin wt.
class HarmonicOscillator : public CountedOde {
 public:
  explicit HarmonicOscillator(double omega) : w_(omega) {}
  int size() const override { return 2; }
  void rhs(double, const double* y, double* ydot) override {
    ++n_rhs;
    ydot[0] = y[1];
    ydot[1] = -w_ * w_ * y[0];
  }
  bool hasJacobian() const override { return true; }
  void jacobian(double, const double*, Eigen::MatrixXd& J) override {
    ++n_jac;
    J << 0, 1, -w_ * w_, 0;
  }
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> jacobianPattern() const override {
    Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> P(2, 2);
    P << false, true, true, false;  // the solver adds the diagonal
    return P;
  }
  Eigen::VectorXd exact(double t, const Eigen::VectorXd& y0) const {
    Eigen::VectorXd y(2);
    y << y0(0) * std::cos(w_ * t) + y0(1) / w_ * std::sin(w_ * t),
        -y0(0) * w_ * std::sin(w_ * t) + y0(1) * std::cos(w_ * t);
    return y;
  }
  std::vector<std::string> stateNames() const override { return {"x", "v"}; }

 private:
  double w_;
};

// 1-DOF "gimbal": x'' = -2 zeta w x' - w^2 (x - u(t)) with a stop |x| <= x_max and the seed's
// plastic impact law (x' := 0). Modes: free, stuck_pos, stuck_neg. Command u = U0 for t < T, then
// a step to -U0 (ramp_rate <= 0) or a ramp U0 - ramp_rate (t - T) down to -U0.
class GimbalStop : public CountedOde {
 public:
  enum Mode { free = 0, stuck_pos = 1, stuck_neg = 2 };
  struct Params {
    double zeta = 0.1, omega = 4 * M_PI, x_max = 5.15 * M_PI / 180;
    double U0 = 0.15, T = 1.0, ramp_rate = 0;
  };
  explicit GimbalStop(const Params& p) : p_(p) {}

  double u(double t) const {
    if (t < p_.T) return p_.U0;
    if (p_.ramp_rate <= 0) return -p_.U0;
    return std::max(p_.U0 - p_.ramp_rate * (t - p_.T), -p_.U0);
  }
  double aFree(double t, double x, double v) const {
    return -2 * p_.zeta * p_.omega * v - p_.omega * p_.omega * (x - u(t));
  }
  int side() const { return mode_ == stuck_pos ? 1 : -1; }

  int size() const override { return 2; }
  void rhs(double t, const double* y, double* ydot) override {
    ++n_rhs;
    ydot[0] = mode_ == free ? y[1] : 0.0;
    ydot[1] = mode_ == free ? aFree(t, y[0], y[1]) : 0.0;
  }
  bool hasJacobian() const override { return true; }
  void jacobian(double, const double*, Eigen::MatrixXd& J) override {
    ++n_jac;
    if (mode_ == free) {
      J << 0, 1, -p_.omega * p_.omega, -2 * p_.zeta * p_.omega;
    } else {
      J.setZero();
    }
  }
  // Free: the stops (rising through +x_max, falling through -x_max). Stuck s: s * a_free at the
  // stop, normalised to order 1, falling through zero (the stop would have to pull).
  int numWitnesses() const override { return mode_ == free ? 2 : 1; }
  void witnesses(double t, const double* y, double* g) override {
    ++n_witness;
    if (mode_ == free) {
      g[0] = (y[0] - p_.x_max) / p_.x_max;
      g[1] = (y[0] + p_.x_max) / p_.x_max;
    } else {
      g[0] = side() * aFree(t, side() * p_.x_max, 0) / (p_.omega * p_.omega * p_.x_max);
    }
  }
  int witnessDirection(int i) const override { return mode_ != free ? -1 : (i == 0 ? 1 : -1); }
  bool handleWitness(double t, Eigen::VectorXd& y, int i, int, EventRecord& ev) override {
    if (mode_ == free) {
      contact(t, y, i == 0 ? 1 : -1, ev);
    } else {
      ev.kind = "release";
      ev.detail = aFree(t, y(0), 0);
      mode_ = free;
    }
    return true;
  }
  bool checkModeExit(double t, Eigen::VectorXd& y, EventRecord& ev) override {
    if (mode_ == free) {
      for (int s : {1, -1}) {
        if (s * y(0) >= p_.x_max && s * y(1) >= 0 && s * aFree(t, s * p_.x_max, 0) > 0) {
          contact(t, y, s, ev);
          return true;
        }
      }
      return false;
    }
    if (side() * aFree(t, side() * p_.x_max, 0) >= 0) return false;
    ev.kind = "release";
    ev.detail = aFree(t, y(0), 0);
    mode_ = free;
    return true;
  }
  int mode() const override { return mode_; }
  void setMode(int m) override { mode_ = static_cast<Mode>(m); }
  std::vector<double> breakpoints(double t0, double t1) const override {
    std::vector<double> b{p_.T};
    if (p_.ramp_rate > 0) b.push_back(p_.T + 2 * p_.U0 / p_.ramp_rate);
    b.erase(std::remove_if(b.begin(), b.end(), [&](double x) { return x <= t0 || x > t1; }),
            b.end());
    return b;
  }
  std::vector<std::string> stateNames() const override { return {"x", "x_dot"}; }

 private:
  // Impact on side s: plastic reset to the stop; stick if the free acceleration there pushes into
  // the stop, else a graze (stays free and leaves at once).
  void contact(double t, Eigen::VectorXd& y, int s, EventRecord& ev) {
    y << s * p_.x_max, 0.0;
    ev.detail = aFree(t, y(0), 0);
    if (s * ev.detail > 0) {
      mode_ = s > 0 ? stuck_pos : stuck_neg;
      ev.kind = s > 0 ? "stick_pos" : "stick_neg";
    } else {
      ev.kind = "graze";
    }
  }
  Params p_;
  Mode mode_ = free;
};

// Analytic free response of x'' = -2 zeta w x' - w^2 (x - u) with constant u from (x0, v0) at t0.
inline double freeResponse(double zeta, double w, double u, double x0, double v0, double tau) {
  const double wd = w * std::sqrt(1 - zeta * zeta), s = zeta * w, e = x0 - u;
  return u + std::exp(-s * tau) * (e * std::cos(wd * tau) + (v0 + s * e) / wd * std::sin(wd * tau));
}

// First tau in (0, tau_max] with f(tau) = level, by scanning for a sign change and bisecting to
// machine precision (an independent oracle for the root finder).
template <class F>
double firstCrossing(F f, double level, double tau_max) {
  const int n = 20000;
  const bool below0 = f(0.0) < level;
  double a = 0;
  for (int i = 1; i <= n; ++i) {
    double b = tau_max * i / n;
    if ((f(b) < level) != below0) {
      for (;;) {
        const double m = 0.5 * (a + b);
        if (m <= a || m >= b) return b;
        ((f(m) < level) == below0 ? a : b) = m;
      }
    }
    a = b;
  }
  throw std::runtime_error("firstCrossing: no crossing found");
}

// Zeno: a ball y'' = -g bouncing with restitution e. The event times accumulate at a finite time,
// so the driver must stop on its chattering guard instead of hanging.
class BouncingBall : public CountedOde {
 public:
  explicit BouncingBall(double e) : e_(e) {}
  int size() const override { return 2; }
  void rhs(double, const double* y, double* ydot) override {
    ++n_rhs;
    ydot[0] = y[1];
    ydot[1] = -9.81;
  }
  int numWitnesses() const override { return 1; }
  void witnesses(double, const double* y, double* g) override {
    ++n_witness;
    g[0] = y[0];
  }
  int witnessDirection(int) const override { return -1; }
  bool handleWitness(double, Eigen::VectorXd& y, int, int, EventRecord& ev) override {
    y << 0.0, -e_ * y(1);
    ev.kind = "bounce";
    return true;
  }
  std::vector<std::string> stateNames() const override { return {"height", "velocity"}; }

 private:
  double e_;
};

// A defective model whose mode-exit condition holds in every mode: after its first event it
// would switch forever at one instant.
class ToggleForever : public CountedOde {
 public:
  int size() const override { return 1; }
  void rhs(double, const double*, double* ydot) override {
    ++n_rhs;
    ydot[0] = 1;
  }
  int numWitnesses() const override { return 1; }
  void witnesses(double, const double* y, double* g) override { g[0] = y[0] - 0.5; }
  int witnessDirection(int) const override { return 1; }
  bool handleWitness(double, Eigen::VectorXd&, int, int, EventRecord& ev) override {
    ev.kind = "switch";
    mode_ = 1 - mode_;
    return true;
  }
  bool checkModeExit(double t, Eigen::VectorXd& y, EventRecord& ev) override {
    if (y(0) < 0.5) return false;
    return handleWitness(t, y, 0, 1, ev);
  }
  int mode() const override { return mode_; }
  std::vector<std::string> stateNames() const override { return {"s"}; }

 private:
  int mode_ = 0;
};

// y' = -y that goes bad from t_bad on: a NaN derivative, or an exception.
class FaultyDecay : public CountedOde {
 public:
  enum class Fault { nan, exception };
  FaultyDecay(double t_bad, Fault f) : t_bad_(t_bad), fault_(f) {}
  int size() const override { return 1; }
  void rhs(double t, const double* y, double* ydot) override {
    ++n_rhs;
    if (t >= t_bad_ && fault_ == Fault::exception) {
      throw std::domain_error("table lookup out of range at t = " + std::to_string(t));
    }
    ydot[0] = t >= t_bad_ ? std::numeric_limits<double>::quiet_NaN() : -y[0];
  }
  std::vector<std::string> stateNames() const override { return {"q"}; }

 private:
  double t_bad_;
  Fault fault_;
};

}  // namespace lvsim::test
