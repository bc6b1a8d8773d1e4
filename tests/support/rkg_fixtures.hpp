#pragma once
// Fixtures for the RKG tests: linear hybrid systems y' = A_m y + b_m sin(Omega t + phi0) whose
// flow in each mode is exact (matrix exponential + particular solution), with an exact
// event-driven reference (scan + bisection on the exact flow), and a smooth nonlinear problem.
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"

namespace lvsim::test {

// y' = A(mode) y + b(mode) sin(Omega t + phi0).
class LinearSinHybrid : public HybridOde {
 public:
  double Omega = 1, phi0 = 0;

  virtual Eigen::MatrixXd A() const = 0;  // of the current mode
  virtual Eigen::VectorXd b() const = 0;

  void rhs(double t, const double* y, double* ydot) override {
    Eigen::Map<const Eigen::VectorXd> yv(y, size());
    Eigen::Map<Eigen::VectorXd>(ydot, size()) = A() * yv + b() * std::sin(Omega * t + phi0);
  }
  // Complex amplitude Y of the particular solution Im(Y e^{i(Omega t + phi0)}): (i Omega - A) Y = b.
  Eigen::VectorXcd amplitude() const {
    const int n = size();
    Eigen::MatrixXcd M = std::complex<double>(0, Omega) * Eigen::MatrixXcd::Identity(n, n) -
                         A().cast<std::complex<double>>();
    return M.partialPivLu().solve(b().cast<std::complex<double>>());
  }
  Eigen::VectorXd particular(double t) const {
    return (amplitude() * std::polar(1.0, Omega * t + phi0)).imag();
  }
  // Exact flow of the current mode from (ta, ya) to t.
  Eigen::VectorXd flow(double ta, const Eigen::VectorXd& ya, double t) const {
    const Eigen::MatrixXd E = (A() * (t - ta)).exp();
    return E * (ya - particular(ta)) + particular(t);
  }
};

inline bool witnessCrossed(double g0, double g1, int dir) {
  const bool rising = g0 < 0 && g1 >= 0, falling = g0 > 0 && g1 <= 0;
  return dir > 0 ? rising : dir < 0 ? falling : (rising || falling);
}

// Exact event-driven solution: exact flow per mode, witnesses scanned every `scan` seconds and
// bisected to rounding, resets by the model's own handleWitness/checkModeExit. The scan must be
// shorter than any interval in which a witness could cross twice.
inline Eigen::VectorXd exactHybrid(LinearSinHybrid& m, double t0, Eigen::VectorXd y0, double t_end,
                                   std::vector<EventRecord>* events = nullptr, double scan = 1e-3) {
  double ta = t0, t = t0;
  Eigen::VectorXd ya = y0;
  auto g = [&m](double tt, const Eigen::VectorXd& yy) {
    Eigen::VectorXd w(m.numWitnesses());
    if (w.size()) m.witnesses(tt, yy.data(), w.data());
    return w;
  };
  auto settle = [&](double te, Eigen::VectorXd& y) {
    for (int n = 0; n < 10; ++n) {
      EventRecord ev;
      if (!m.checkModeExit(te, y, ev)) return;
      ev.t = te;
      if (events) events->push_back(ev);
    }
    throw std::runtime_error("exactHybrid: chatter");
  };
  settle(ta, ya);
  while (t < t_end) {
    const double t1 = std::min(t + scan, t_end);
    const Eigen::VectorXd g0 = g(t, m.flow(ta, ya, t)), g1 = g(t1, m.flow(ta, ya, t1));
    int hit = -1;
    double hi = t1;
    for (int i = 0; i < g0.size(); ++i) {
      if (!witnessCrossed(g0(i), g1(i), m.witnessDirection(i))) continue;
      double a = t, b = t1;  // bisection: a pre-crossing, b post-crossing
      while (b - a > 4 * std::numeric_limits<double>::epsilon() * std::abs(b)) {
        const double c = 0.5 * (a + b);
        if (c <= a || c >= b) break;
        (witnessCrossed(g0(i), g(c, m.flow(ta, ya, c))(i), m.witnessDirection(i)) ? b : a) = c;
      }
      if (hit < 0 || b < hi) { hit = i; hi = b; }
    }
    if (hit < 0) { t = t1; continue; }
    Eigen::VectorXd y = m.flow(ta, ya, hi);
    EventRecord ev;
    const int dir = g1(hit) > g0(hit) ? 1 : -1;
    if (m.handleWitness(hi, y, hit, dir, ev)) {
      ev.t = hi;
      if (events) events->push_back(ev);
      settle(hi, y);
    }
    ta = t = hi;
    ya = y;
  }
  return m.flow(ta, ya, t_end);
}

// 1-DOF stop: x'' = -2 zeta w x' - w^2 (x - u), u = U sin(Omega t + phi0), |x| <= x_max.
// Modes 0 free, +1/-1 stuck on +/- x_max. Contact: x = s x_max, x' = 0, stuck; the stuck mode is
// left at once (checkModeExit) or later (witness) when the free acceleration points inside.
class Stop1Dof : public LinearSinHybrid {
 public:
  double w = 2 * M_PI, zeta = 0.05, U = 0.08, x_max = 0.1;
  int mode_ = 0;

  int size() const override { return 2; }
  int mode() const override { return mode_; }
  void setMode(int m) override { mode_ = m; }
  std::vector<std::string> stateNames() const override { return {"x [m]", "x' [m/s]"}; }
  Eigen::MatrixXd A() const override {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
    if (mode_ == 0) a << 0, 1, -w * w, -2 * zeta * w;
    return a;
  }
  Eigen::VectorXd b() const override {
    return Eigen::Vector2d(0, mode_ == 0 ? w * w * U : 0.0);
  }
  // Free acceleration at (x, v).
  double aFree(double t, double x, double v) const {
    return -2 * zeta * w * v - w * w * (x - U * std::sin(Omega * t + phi0));
  }
  int numWitnesses() const override { return mode_ == 0 ? 2 : 1; }
  int witnessDirection(int i) const override { return mode_ == 0 && i == 0 ? 1 : -1; }
  void witnesses(double t, const double* y, double* g) override {
    if (mode_ == 0) {
      g[0] = y[0] - x_max;
      g[1] = y[0] + x_max;
    } else {
      g[0] = mode_ * aFree(t, mode_ * x_max, 0.0);
    }
  }
  bool handleWitness(double t, Eigen::VectorXd& y, int i, int, EventRecord& ev) override {
    if (mode_ != 0) {
      ev.kind = "release";
      mode_ = 0;
      return true;
    }
    const int s = i == 0 ? 1 : -1;
    y << s * x_max, 0.0;
    mode_ = s;
    ev.kind = s > 0 ? "stick_pos" : "stick_neg";
    ev.detail = aFree(t, y(0), 0.0);
    return true;
  }
  bool checkModeExit(double t, Eigen::VectorXd&, EventRecord& ev) override {
    if (mode_ == 0 || mode_ * aFree(t, mode_ * x_max, 0.0) > 0) return false;
    ev.kind = "graze";
    mode_ = 0;
    return true;
  }
};

// 2-DOF tail-wags-dog fixture: vehicle attitude phi (inertia I_v), engine angle beta relative to
// it (inertia I_E); T = I_v phi'^2/2 + I_E (phi' + beta')^2/2. The actuator torque
// tau = -k_E (beta - beta_A) - c_E beta', beta_A = A_act sin(Omega t + phi0), acts between them
// (no net torque on the pair); Q_phi = -k_v phi - c_v phi'. State (phi, beta, phi', beta').
// Free: phi'' = (Q_phi - tau)/I_v, beta'' = tau/I_E - phi''. Stuck s: beta = s beta_max,
// beta' = 0, phi'' = Q_phi/(I_v + I_E). Impact law: momentum (phi' += I_E beta'/(I_v + I_E)) or
// seed (beta' = 0 only). clamp = true: the literal 1967 configuration, free equations only and
// postStep clamping beta, beta' = 0 (seed).
class Gimbal2Dof : public LinearSinHybrid {
 public:
  double I_v = 1.0, I_E = 0.25, k_E = 0.25 * std::pow(4 * M_PI, 2), c_E = 2 * 0.3 * 4 * M_PI * 0.25;
  double k_v = 0, c_v = 0, beta_max = 0.09, A_act = 0.2;
  bool momentum_impact = true, clamp = false;
  int mode_ = 0;

  int size() const override { return 4; }
  int mode() const override { return mode_; }
  void setMode(int m) override { mode_ = m; }
  std::vector<std::string> stateNames() const override {
    return {"phi [rad]", "beta [rad]", "phi' [rad/s]", "beta' [rad/s]"};
  }
  // Rows of the free accelerations: [phi'' ; beta''] = F y + f sin(theta).
  Eigen::Matrix<double, 2, 4> freeRows() const {
    Eigen::RowVector4d tau(0, -k_E, 0, -c_E), Q(-k_v, 0, -c_v, 0);
    Eigen::Matrix<double, 2, 4> F;
    F.row(0) = (Q - tau) / I_v;
    F.row(1) = tau / I_E - F.row(0);
    return F;
  }
  Eigen::Vector2d freeForcing() const {
    const double tb = k_E * A_act;
    return Eigen::Vector2d(-tb / I_v, tb / I_E + tb / I_v);
  }
  Eigen::MatrixXd A() const override {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
    a(0, 2) = 1;
    if (mode_ == 0) {
      a(1, 3) = 1;
      a.bottomRows(2) = freeRows();
    } else {
      a(2, 0) = -k_v / (I_v + I_E);
      a(2, 2) = -c_v / (I_v + I_E);
    }
    return a;
  }
  Eigen::VectorXd b() const override {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(4);
    if (mode_ == 0) {
      const Eigen::Vector2d f = freeForcing();
      v(2) = f(0);
      v(3) = f(1);
    }
    return v;
  }
  double betaDdotFree(double t, const Eigen::Vector4d& y) const {
    return freeRows().row(1).dot(y) + freeForcing()(1) * std::sin(Omega * t + phi0);
  }
  double stuckWitness(double t, const double* y) const {
    const Eigen::Vector4d ys(y[0], mode_ * beta_max, y[2], 0.0);
    return mode_ * betaDdotFree(t, ys);
  }
  int numWitnesses() const override { return clamp ? 0 : mode_ == 0 ? 2 : 1; }
  int witnessDirection(int i) const override { return mode_ == 0 && i == 0 ? 1 : -1; }
  void witnesses(double t, const double* y, double* g) override {
    if (mode_ == 0) {
      g[0] = y[1] - beta_max;
      g[1] = y[1] + beta_max;
    } else {
      g[0] = stuckWitness(t, y);
    }
  }
  bool handleWitness(double t, Eigen::VectorXd& y, int i, int, EventRecord& ev) override {
    if (mode_ != 0) {
      ev.kind = "release";
      mode_ = 0;
      return true;
    }
    const int s = i == 0 ? 1 : -1;
    if (momentum_impact) y(2) += I_E * y(3) / (I_v + I_E);
    y(1) = s * beta_max;
    y(3) = 0;
    mode_ = s;
    ev.kind = s > 0 ? "stick_pos" : "stick_neg";
    ev.detail = betaDdotFree(t, y);
    return true;
  }
  bool checkModeExit(double t, Eigen::VectorXd& y, EventRecord& ev) override {
    if (mode_ == 0 || stuckWitness(t, y.data()) > 0) return false;
    ev.kind = "graze";
    mode_ = 0;
    return true;
  }
  bool postStep(double, Eigen::VectorXd& y) override {
    if (!clamp || std::abs(y(1)) <= beta_max) return false;
    y(1) = y(1) > 0 ? beta_max : -beta_max;
    y(3) = 0;
    return true;
  }
  // Generalised momentum of phi, (M q')_phi = (I_v + I_E) phi' + I_E beta'.
  double p_phi(const Eigen::VectorXd& y) const { return (I_v + I_E) * y(2) + I_E * y(3); }
};

// Chooses phi0 so that component k of the steady state rises through `level` at t_s; returns the
// steady state at t = 0 (a start without transient).
inline Eigen::VectorXd alignCrossing(LinearSinHybrid& m, int k, double level, double t_s) {
  const std::complex<double> Yk = m.amplitude()(k);
  if (std::abs(Yk) <= level) throw std::logic_error("alignCrossing: amplitude below level");
  m.phi0 = std::asin(level / std::abs(Yk)) - std::arg(Yk) - m.Omega * t_s;
  return m.particular(0.0);
}

// Smooth 4-D problem: damped linear oscillator (x, x') and a nonlinear pendulum (th, th').
class SmoothOde : public HybridOde {
 public:
  int size() const override { return 4; }
  void rhs(double t, const double* y, double* yd) override {
    yd[0] = y[1];
    yd[1] = -4.0 * y[0] - 0.1 * y[1] + 0.5 * std::cos(1.3 * t);
    yd[2] = y[3];
    yd[3] = -9.81 * std::sin(y[2]);
  }
  std::vector<std::string> stateNames() const override { return {"x", "x'", "th", "th'"}; }
};

}  // namespace lvsim::test
