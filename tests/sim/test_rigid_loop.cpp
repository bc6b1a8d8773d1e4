// The rigid-only vehicle through the production path of `lvsim linearize` (buildProblem ->
// linearizeAt -> respondOnGrid, the functions cmd_linearize calls): its closed-loop poles are the
// roots of the closed-form characteristic polynomial, and its gain and phase margins are those of
// the closed-form loop transfer L(s), both derived from the seed's pitch-plane equations with the
// vehicle's own Section 2 coefficients (docs/linear-analysis.md, "The rigid-only vehicle").
//
// The vehicle: the synthetic point of support/closed_loop_vehicle.hpp with every bending and slosh
// coupling zero (mode shapes and aero integrals 0 at the engine, sensors and tanks; slosh masses 0)
// and no engine inertia (m_E = 0, and C_E = -n_E I_E / I set to 0: the limit I_E -> 0, in which
// B_E = D_E = L_E = P_E = K_E = 0 and J_E = 1). The model cannot remove the engine servo
// (omega_E, zeta_E), the actuator A(s) or the roll-off 1/q3 of F_N (Option A): they are kept and
// are in the closed form. F_N's notch q1/q2 and F_rg are unity (q1 = q2, omega_r1 = omega_r2), and
// only a0, a1 act (K_N = 1, g2 = g3 = g4 = a2 = 0).
//
// Rigid equations (equations-notes §3, alpha = phi - Y'/V, linear aero, v = Y'):
//   s v = U_t phi + A_t alpha + B_t beta,     s^2 phi = -A_r alpha - B_r beta,
//   (s^2 + Nbar_E s + N_E) beta = N_E beta_A - J_E s^2 phi,   beta_A = A(s) beta_c,
//   beta_c = K_N (a0 + a1 s) phi / q3(s).
// Eliminating v:  P_phi phi + P_beta beta = 0 with (a = A_t/V)
//   P_phi = (s + a)(s^2 + A_r) - (A_r/V)(U_t + A_t),   P_beta = B_r (s + a) - (A_r/V) B_t.
// With A = N_A/D_A, C = N_C/D_C = K_N (a0 + a1 s)/q3, E = s^2 + Nbar_E s + N_E and
// Q = E P_phi - J_E s^2 P_beta, the loop broken at beta_c (negative feedback, 1 + L = 0) is
//   L(s) = N_E N_A N_C P_beta / (D_A D_C Q),  and  Delta(s) = D_A D_C Q + N_E N_A N_C P_beta
// (degree 11). The other 17 eigenvalues of the 28-state model are decoupled in closed form: Y (0),
// q2 (the cancelled notch), F_rg (-omega_r2), F_a (-omega_a), and the three bending and three
// slosh oscillators s^2 + Gbar_bl s + G_bl, s^2 + Nbar_sl s + N_sl.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "lvsim/sim/linear.hpp"
#include "lvsim/sim/problem.hpp"
#include "support/closed_loop_vehicle.hpp"

namespace lvsim {
namespace {

using cd = std::complex<double>;
using Poly = std::vector<double>;  // ascending powers of s

Poly operator*(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < b.size(); ++k) c[i + k] += a[i] * b[k];
  return c;
}

Poly operator+(const Poly& a, const Poly& b) {
  Poly c(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) c[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) c[i] += b[i];
  return c;
}

Poly operator*(double k, Poly a) {
  for (double& x : a) x *= k;
  return a;
}

template <class T>
T eval(const Poly& p, T s) {
  T v = 0;
  for (auto it = p.rbegin(); it != p.rend(); ++it) v = v * s + *it;
  return v;
}

Poly derivative(const Poly& p) {
  Poly d;
  for (std::size_t k = 1; k < p.size(); ++k) d.push_back(static_cast<double>(k) * p[k]);
  return d;
}

// Roots of p: eigenvalues of the companion matrix of p(sigma z), sigma = |p0/pn|^(1/n) balancing
// the coefficients.
std::vector<cd> companionRoots(const Poly& p) {
  const int n = static_cast<int>(p.size()) - 1;
  const double sigma = std::pow(std::abs(p.front() / p.back()), 1.0 / n);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) C(k, n - 1) = -p[k] * std::pow(sigma, k - n) / p.back();
  for (int k = 1; k < n; ++k) C(k, k - 1) = 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  std::vector<cd> r;
  for (const cd& z : es.eigenvalues()) r.push_back(sigma * z);
  return r;
}

// Newton from s on f (p evaluated in factored form, the accurate one) with p's expanded derivative:
// the root to the rounding of f.
template <class T, class F>
T newton(const F& f, const Poly& p, T s) {
  const Poly dp = derivative(p);
  for (int it = 0; it < 30; ++it) {
    const T ds = f(s) / eval(dp, s);
    s -= ds;
    if (std::abs(ds) <= 1e-16 * std::abs(s)) break;
  }
  return s;
}

// The monic quadratic s^2 + b s + c and its roots.
std::vector<cd> quadraticRoots(double b, double c) {
  const cd d = std::sqrt(cd(b * b - 4 * c));
  const cd r1 = (-b - (b >= 0 ? d : -d)) / 2.0;  // no cancellation; r2 from the product
  return {r1, c / r1};
}

// ------------------------------------------------------------------------------------------------
// The vehicle and its configuration

constexpr double kT = 60.0;  // s, the frozen time (the synthetic point's)
constexpr double kA0 = 0.9, kA1 = 0.69;

PhysicalPoint rigidPoint() {
  PhysicalPoint p = test::syntheticPoint(2.0e4);
  p.m_E = 0;  // B_E = L_E = P_E = 0; with Y_E = Yp_E = 0 also D_E = K_E = 0
  p.m_s.setZero();
  p.Y_E.setZero(), p.Yp_E.setZero(), p.Y_s.setZero(), p.Yp_s.setZero();
  p.Y_a.setZero(), p.Yp_a.setZero(), p.Yp_G.setZero(), p.Yp_RG.setZero();
  p.C_Nbl.setZero(), p.C_mbl.setZero(), p.C_Abl.setZero(), p.C_bl.setZero(), p.C_dbl.setZero();
  p.Mp_eta.setZero();
  return p;
}

Section2 rigidCoefficients() {
  Section2 c = computeSection2(rigidPoint(), Variant::Resolved);
  c.C_E = 0;  // -n_E I_E / I -> 0 with I_E (the beta row is per unit engine inertia and keeps J_E = 1)
  return c;
}

FilterConstants rigidFilters() {
  FilterConstants f;
  f.zeta1 = f.zeta2 = 0.5, f.omega1 = f.omega2 = 20;  // q1/q2 = 1
  f.zeta3 = 0.7, f.omega3 = 40;                        // the roll-off 1/q3 stays
  f.omega_r1 = f.omega_r2 = 30;                        // F_rg = 1
  f.omega_a = 15;
  return f;
}

SimCase rigidCase() {
  SimCase c;
  c.t0 = kT, c.t_final = kT + 1;
  c.control.option = ControlOption::One;
  c.control.notch = NotchOption::A;
  c.control.filters = rigidFilters();
  c.control.gains = GainSchedule(test::constantGains(kA0, kA1, 0, 0, 0));
  c.control.actuator = true;
  return c;
}

// `lvsim linearize` at kT on its default grid and trim (cmd_linearize: buildRun -> buildProblem,
// then linearizeAt with the default TrimSpec, frequencyGrid(0.01, 100, 50, modal), respondOnGrid).
FrozenResponse linearizeRigid(const Section2& c) {
  DataProgramResult data;
  data.points = {rigidPoint()};
  data.coefficients = {c};
  const Problem problem = buildProblem(rigidCase(), std::move(data));
  const ModeGroups groups = modeGroups(*problem.model);
  FrozenLinearization f = linearizeAt(*problem.model, kT, TrimSpec{}, groups);
  const std::vector<double> grid = frequencyGrid(0.01, 100, 50, modalFrequencies(f));
  return respondOnGrid(std::move(f), grid, groups);
}

// ------------------------------------------------------------------------------------------------
// The closed form (header comment), from the Section 2 coefficients, the filter constants, the
// gains and the seed's actuator A(s) = 3.3e3 (s^2 + 5.35 s + 2547) / ((s^2 + 29.9 s + 1188)(s^2 + 135 s + 7090)).
struct RigidLoop {
  Poly P_phi, P_beta, E, N_A, D_A, N_C, D_C;
  double N_E = 0, J_E = 0;

  explicit RigidLoop(const Section2& c, double a0 = kA0, double a1 = kA1) {
    const double a = c.A_t / c.V, k = c.A_r / c.V;
    P_phi = Poly{a, 1} * Poly{c.A_r, 0, 1} + Poly{-k * (c.U_t + c.A_t)};
    P_beta = Poly{c.B_r * a - k * c.B_t, c.B_r};
    E = {c.N_E, c.Nbar_E, 1};
    N_E = c.N_E, J_E = c.J_E;
    N_A = 3.3e3 * Poly{2547, 5.35, 1};
    D_A = Poly{1188, 29.9, 1} * Poly{7090, 135, 1};
    const FilterConstants f = rigidFilters();
    N_C = Poly{a0, a1};  // K_N = 1
    D_C = {1, 2 * f.zeta3 / f.omega3, 1 / (f.omega3 * f.omega3)};
  }
  Poly Q() const { return E * P_phi + (-J_E) * (Poly{0, 0, 1} * P_beta); }
  Poly numerator() const { return N_E * (N_A * N_C * P_beta); }
  Poly denominator() const { return D_A * D_C * Q(); }
  Poly characteristic() const { return denominator() + numerator(); }

  // Factored evaluations (accurate near the roots, unlike the expanded polynomials).
  cd num(cd s) const { return N_E * eval(N_A, s) * eval(N_C, s) * eval(P_beta, s); }
  cd den(cd s) const {
    const cd q = eval(E, s) * eval(P_phi, s) - J_E * s * s * eval(P_beta, s);
    return eval(D_A, s) * eval(D_C, s) * q;
  }
  cd L(double w) const { return num(cd(0, w)) / den(cd(0, w)); }
};

// p(j w) = Ev(w^2) + j w Od(w^2).
void evenOdd(const Poly& p, Poly& ev, Poly& od) {
  ev.clear(), od.clear();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double sgn = (k / 2) % 2 == 0 ? 1.0 : -1.0;  // j^k = sgn (k even) or sgn j (k odd)
    (k % 2 == 0 ? ev : od).push_back(sgn * p[k]);
  }
}

// Every crossing of the closed-form L(j w) in (w_min, w_max), from polynomials in x = w^2:
//   gain crossover  |N|^2 - |D|^2 = Ev_N^2 + x Od_N^2 - Ev_D^2 - x Od_D^2 = 0,
//   phase crossover Im(N conj D)/w = Od_N Ev_D - Ev_N Od_D = 0 with Re(N conj D) < 0;
// their positive real roots, refined by Newton on the factored L (not a grid, not a bisection).
std::vector<Crossing> analyticCrossings(const RigidLoop& l, double w_min, double w_max) {
  Poly eN, oN, eD, oD;
  evenOdd(l.numerator(), eN, oN);
  evenOdd(l.denominator(), eD, oD);
  const Poly xp{0, 1};  // x
  const Poly gain = eN * eN + xp * oN * oN + (-1.0) * (eD * eD + xp * oD * oD);
  const Poly phase = oN * eD + (-1.0) * (eN * oD);
  const auto gainF = [&](double x) {
    const cd jw(0, std::sqrt(x));
    return std::norm(l.num(jw)) - std::norm(l.den(jw));
  };
  const auto phaseF = [&](double x) {
    const cd jw(0, std::sqrt(x));
    return (l.num(jw) * std::conj(l.den(jw))).imag() / jw.imag();
  };
  std::vector<Crossing> out;
  auto collect = [&](const Poly& p, const auto& f, CrossingKind kind) {
    for (const cd& r : companionRoots(p)) {
      if (std::abs(r.imag()) > 1e-6 * std::abs(r) || r.real() <= 0) continue;  // not a real frequency
      const double w = std::sqrt(newton(f, p, r.real()));
      if (w <= w_min || w >= w_max) continue;
      const cd Lw = l.L(w);
      if (kind == CrossingKind::Gain) {
        const double pm = 180 + std::arg(Lw) * 180 / M_PI;
        out.push_back({kind, w, pm > 180 ? pm - 360 : pm});
      } else if (Lw.real() < 0) {
        out.push_back({kind, w, -20 * std::log10(std::abs(Lw))});
      }
    }
  };
  collect(gain, gainF, CrossingKind::Gain);
  collect(phase, phaseF, CrossingKind::Phase);
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.w < b.w; });
  return out;
}

// Every eigenvalue of the 28-state model in closed form: the roots of Delta and the decoupled factors.
std::vector<cd> closedFormPoles(const Section2& c, const RigidLoop& l) {
  const Poly delta = l.characteristic();
  std::vector<cd> p;
  for (const cd& r : companionRoots(delta)) p.push_back(newton([&](cd s) { return l.den(s) + l.num(s); }, delta, r));
  const FilterConstants f = rigidFilters();
  auto add = [&](const std::vector<cd>& r) { p.insert(p.end(), r.begin(), r.end()); };
  add({0.0, -f.omega_r2, -f.omega_a});                                   // Y, F_rg, F_a
  add(quadraticRoots(2 * f.zeta2 * f.omega2, f.omega2 * f.omega2));      // the cancelled notch q2
  for (int i = 0; i < kModes; ++i) add(quadraticRoots(c.Gbar_bl(i), c.G_bl(i)));
  for (int j = 0; j < kTanks; ++j) add(quadraticRoots(c.Nbar_sl(j), c.N_sl(j)));
  return p;
}

TEST(RigidLoop, TheVehicleIsRigidOnly) {
  const Section2 c = rigidCoefficients();
  for (double v : {c.B_E, c.C_E, c.L_E, c.P_E}) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(c.J_E, 1.0);
  for (const Vec3* v : {&c.D_E, &c.K_E, &c.G_tl, &c.G_rl, &c.Nbar_tl, &c.Nbar_rl, &c.N_rl, &c.B_bl, &c.N_alpha,
                        &c.Yp_G, &c.Yp_RG})
    EXPECT_EQ(v->cwiseAbs().maxCoeff(), 0.0);
  for (const Mat3* m : {&c.Nbar_bl, &c.N_bl, &c.N_eta, &c.N_etadot, &c.Gbar_sl, &c.G_sl})
    EXPECT_EQ(m->cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(c.A_r, 0.0) << "the test vehicle is aerodynamically unstable, as Saturn V";
}

// Tolerance 1e-10 max|lambda|: the eigensolver's first-order rounding bound on lambda_i,
// eps ||J||_F kappa_i (kappa_i = |w_i| |v_i| with W V = I, the eigenvalue condition number), is
// below it for every pole (checked: its largest, 6.4e-11 max|lambda|, is the nearly defective pair
// of the drift Y (0) and the closed-loop drift-rate pole (-0.0049 1/s), kappa 2350); the closed-form roots
// are refined on the factored polynomial to its rounding, far below.
TEST(RigidLoop, ClosedLoopPolesAreTheRootsOfTheClosedFormCharacteristicPolynomial) {
  const Section2 c = rigidCoefficients();
  const FrozenResponse lin = linearizeRigid(c);
  const std::vector<Eigenmode>& modes = lin.f.closed;
  const std::vector<cd> exact = closedFormPoles(c, RigidLoop(c));
  ASSERT_EQ(exact.size(), modes.size());
  ASSERT_EQ(modes.size(), 28u);
  double lmax = 0;
  for (const Eigenmode& m : modes) lmax = std::max(lmax, std::abs(m.lambda));
  const double tol = 1e-10 * lmax;

  const Eigen::MatrixXd& J = lin.f.lin.J;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(J);
  const Eigen::MatrixXcd W = es.eigenvectors().inverse();
  double bound = 0;
  for (int i = 0; i < J.rows(); ++i)
    bound = std::max(bound, W.row(i).norm() * es.eigenvectors().col(i).norm());  // kappa_i (W V = I)
  bound *= std::numeric_limits<double>::epsilon() * J.norm();
  EXPECT_LE(bound, tol) << "eigenvalue rounding bound " << bound;

  std::vector<bool> used(modes.size(), false);
  double worst = 0;
  for (const cd& r : exact) {
    std::size_t best = modes.size();
    for (std::size_t k = 0; k < modes.size(); ++k)
      if (!used[k] && (best == modes.size() || std::abs(modes[k].lambda - r) < std::abs(modes[best].lambda - r))) best = k;
    used[best] = true;
    const double d = std::abs(modes[best].lambda - r);
    worst = std::max(worst, d);
    EXPECT_LE(d, tol) << "closed form " << r << ", linearize " << modes[best].lambda;
  }
  std::cout << "[ rigid ] max|lambda| " << lmax << ", worst pole difference " << worst / lmax
            << " max|lambda|, rounding bound " << bound / lmax << " max|lambda|\n";
}

// Tolerance 1e-8 (deg, dB; relative in w): both sides locate the crossing to the resolution of
// double and evaluate L to ~1e-13 relative (LU solve vs factored polynomials).
TEST(RigidLoop, MarginsAreThoseOfTheClosedFormLoopTransfer) {
  const Section2 c = rigidCoefficients();
  const FrozenResponse lin = linearizeRigid(c);
  const std::vector<Crossing>& got = lin.crossings;
  const std::vector<Crossing> exact = analyticCrossings(RigidLoop(c), 0.01, 100);
  ASSERT_EQ(got.size(), exact.size());
  // The rigid band's three crossings, as linearize classifies them (the static one at w = 0 is not on
  // linearize's grid, which starts at 0.01 rad/s; L(0) > 0 here anyway).
  const std::vector<std::string> classes = {"aero_gm_low", "rigid_pm", "rigid_gm_high"};
  ASSERT_EQ(exact.size(), classes.size());
  for (std::size_t k = 0; k < exact.size(); ++k) {
    const char* kind = exact[k].kind == CrossingKind::Gain ? "gain" : "phase";
    EXPECT_EQ(got[k].kind, exact[k].kind) << k;
    EXPECT_NEAR(got[k].w, exact[k].w, 1e-8 * exact[k].w) << kind << " crossover " << k;
    EXPECT_NEAR(got[k].margin, exact[k].margin, 1e-8) << kind << " crossover " << k;
    EXPECT_EQ(lin.classes.names.at(lin.classes.of_crossing.at(k)), classes[k]) << k;
    std::cout << "[ rigid ] " << classes[k] << ": w " << exact[k].w << " rad/s (relative diff "
              << got[k].w / exact[k].w - 1 << "), margin " << exact[k].margin << " (diff "
              << got[k].margin - exact[k].margin << ")\n";
  }
}

}  // namespace
}  // namespace lvsim
