#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "lvsim/model/filters.hpp"

using namespace lvsim;
using cd = std::complex<double>;

namespace {

// Plausible (not Saturn V) constants: corners spread from 2 to 60 rad/s, lightly damped notch zeros.
FilterConstants constants() {
  FilterConstants c;
  c.zeta1 = 0.05; c.zeta2 = 0.1; c.zeta3 = 0.5; c.zeta4 = 0.6;
  c.zeta5 = 0.1;  c.zeta6 = 0.2; c.zeta7 = 0.5; c.zeta8 = 0.7;
  c.omega1 = 12; c.omega2 = 30; c.omega3 = 15; c.omega4 = 35; c.omega5 = 50;
  c.omega6 = 20; c.omega7 = 12; c.omega8 = 25; c.omega9 = 40;
  c.omega_r1 = 2; c.omega_r2 = 20; c.omega_a = 5;
  return c;
}

// The seed's factors, written out independently of the library.
cd qs(double zeta, double omega, cd s) { return 1.0 + (2 * zeta / omega) * s + s * s / (omega * omega); }
cd ls(double omega, cd s) { return 1.0 + s / omega; }
cd actuatorSeed(cd s) {
  return 3.3e3 * (s * s + 5.35 * s + 2547.0) / ((s * s + 29.9 * s + 1188.0) * (s * s + 135.0 * s + 7090.0));
}

std::vector<double> logSpaced(double lo, double hi, int n) {
  std::vector<double> w;
  for (int i = 0; i < n; ++i) w.push_back(lo * std::pow(hi / lo, double(i) / (n - 1)));
  return w;
}

struct Case {
  const char* name;
  Cascade filter;
  std::function<cd(cd)> seed;
};

std::vector<Case> cases() {
  const FilterConstants c = constants();
  return {
      {"F_N A", makeF_N(NotchOption::A, c),
       [c](cd s) { return qs(c.zeta1, c.omega1, s) / (qs(c.zeta2, c.omega2, s) * qs(c.zeta3, c.omega3, s)); }},
      {"F_N B", makeF_N(NotchOption::B, c),
       [c](cd s) {
         return qs(c.zeta1, c.omega1, s) * qs(c.zeta2, c.omega2, s) /
                (qs(c.zeta3, c.omega3, s) * qs(c.zeta4, c.omega4, s) * ls(c.omega5, s));
       }},
      {"F_N C", makeF_N(NotchOption::C, c),
       [c](cd s) {
         return qs(c.zeta1, c.omega1, s) * qs(c.zeta2, c.omega2, s) /
                (qs(c.zeta3, c.omega3, s) * qs(c.zeta4, c.omega4, s) * qs(c.zeta5, c.omega5, s));
       }},
      {"F_pg", makeF_pg(c),
       [c](cd s) {
         return qs(c.zeta1, c.omega1, s) * ls(c.omega2, s) / (qs(c.zeta3, c.omega3, s) * qs(c.zeta4, c.omega4, s));
       }},
      {"F_rg 1", makeF_rg1(c), [c](cd s) { return ls(c.omega_r1, s) / ls(c.omega_r2, s); }},
      {"F_rg 2", makeF_rg2(c),
       [c](cd s) {
         return qs(c.zeta5, c.omega5, s) * qs(c.zeta6, c.omega6, s) /
                (qs(c.zeta7, c.omega7, s) * qs(c.zeta8, c.omega8, s) * ls(c.omega9, s));
       }},
      {"F_a", makeF_a(c), [c](cd s) { return 1.0 / ls(c.omega_a, s); }},
      {"actuator", makeActuator(), actuatorSeed},
  };
}

double relErr(cd a, cd b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

// Tolerance 1e-12 relative: the LU solve is backward stable and these systems have at most 6 states;
// the lightly damped notches (|G| down to ~0.05) amplify rounding ~20x. Observed worst: 4e-14
// (factored), 8e-14 (companion), at 41 frequencies from 0.01 to 1000 rad/s.
TEST(Filters, RealisationsMatchSeedTransferFunction) {
  for (const auto& k : cases()) {
    const StateSpace fac = k.filter.realizeFactored(), comp = k.filter.realizeCompanion();
    const TransferFunction tf = k.filter.product();
    double worstFac = 0, worstComp = 0, worstTf = 0, worstPair = 0;
    for (double w : logSpaced(1e-2, 1e3, 41)) {
      const cd ref = k.seed(cd(0, w));
      worstTf = std::max(worstTf, relErr(tf.eval(cd(0, w)), ref));
      worstFac = std::max(worstFac, relErr(frequencyResponse(fac, w), ref));
      worstComp = std::max(worstComp, relErr(frequencyResponse(comp, w), ref));
      worstPair = std::max(worstPair, relErr(frequencyResponse(comp, w), frequencyResponse(fac, w)));
    }
    EXPECT_LT(worstPair, 1e-12) << k.name;
    EXPECT_LT(worstTf, 1e-12) << k.name;
    EXPECT_LT(worstFac, 1e-12) << k.name;
    EXPECT_LT(worstComp, 1e-12) << k.name;
    EXPECT_EQ(fac.size(), comp.size()) << k.name;
  }
}

TEST(Filters, StateDimensionsAndFeedThrough) {
  // Orders from the seed's formulas; only F_rg Option 1 (n = m) has feed-through d = omega_r2/omega_r1.
  const FilterConstants c = constants();
  EXPECT_EQ(makeF_N(NotchOption::A, c).realizeFactored().size(), 4);
  EXPECT_EQ(makeF_N(NotchOption::B, c).realizeFactored().size(), 5);
  EXPECT_EQ(makeF_N(NotchOption::C, c).realizeFactored().size(), 6);
  EXPECT_EQ(makeF_pg(c).realizeFactored().size(), 4);
  EXPECT_EQ(makeF_rg2(c).realizeFactored().size(), 5);
  EXPECT_EQ(makeF_a(c).realizeFactored().size(), 1);
  EXPECT_EQ(makeActuator().realizeFactored().size(), 4);
  const StateSpace rg = makeF_rg1(c).realizeFactored();
  ASSERT_EQ(rg.size(), 1);
  EXPECT_DOUBLE_EQ(rg.D, c.omega_r2 / c.omega_r1);
  EXPECT_DOUBLE_EQ(rg.A(0, 0), -c.omega_r2);           // zdot = omega_r2 (e_i - z)
  EXPECT_DOUBLE_EQ(rg.C(0) * rg.B(0), c.omega_r2 * (1 - rg.D));
  for (const auto& k : cases())
    if (std::string(k.name) != "F_rg 1") {
      EXPECT_EQ(k.filter.realizeFactored().D, 0.0) << k.name;
      EXPECT_EQ(k.filter.realizeCompanion().D, 0.0) << k.name;
    }
}

TEST(Filters, ActuatorDcGainAndGainConstant) {
  // 3.3e3 * 2547 / (1188 * 7090) = 8405100 / 8422920 = 0.9978843...
  EXPECT_NEAR(actuatorK_A, 0.997884, 5e-7);
  EXPECT_NEAR(transferAt(makeActuator().realizeFactored(), 0.0).real(), 0.99788, 5e-6);
  EXPECT_NEAR(transferAt(makeActuator().realizeCompanion(), 0.0).real(), 0.99788, 5e-6);
  // The B.38 normalisation leaves N(0) = D(0) = 1, so the DC gain is exactly the explicit K_A.
  EXPECT_NEAR(transferAt(makeActuator().realizeFactored(), 0.0).real(), actuatorK_A, 1e-15);
}

TEST(Filters, ActuatorPolesAndZerosMatchNotes) {
  // Poles: eigenvalues of the realisation; zeros: roots of the numerator quadratic (by hand).
  Eigen::VectorXcd ev = makeActuator().realizeFactored().A.eigenvalues();
  std::vector<cd> p(ev.data(), ev.data() + ev.size());
  std::sort(p.begin(), p.end(), [](cd a, cd b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  // Printed to 2 decimals: tolerance half a unit in the last place.
  const cd expect[] = {{-14.95, 31.06}, {-14.95, -31.06}, {-67.50, 50.34}, {-67.50, -50.34}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p[i].real(), expect[i].real(), 0.005) << i;
    EXPECT_NEAR(p[i].imag(), expect[i].imag(), 0.005) << i;
  }
  const cd z(-5.35 / 2, std::sqrt(2547 - 5.35 * 5.35 / 4));
  EXPECT_NEAR(z.real(), -2.675, 0.0005);
  EXPECT_NEAR(z.imag(), 50.40, 0.005);
  // The realisation vanishes at the zero: |G(z)| relative to K_A is rounding-level.
  EXPECT_LT(std::abs(transferAt(makeActuator().realizeFactored(), z)), 1e-12);
  EXPECT_LT(std::abs(transferAt(makeActuator().realizeCompanion(), z)), 1e-9);
  // Notes: -25 dB notch, |A(j 50.47)| = 0.054.
  EXPECT_NEAR(std::abs(frequencyResponse(makeActuator().realizeFactored(), 50.47)), 0.054, 5e-4);
}

namespace {
// Unit-step response of a realisation: y = C A^-1 (e^{At} - I) B + D (exact for nonsingular A).
double stepResponse(const StateSpace& ss, double t) {
  const Eigen::MatrixXd E = (ss.A * t).exp();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(ss.size(), ss.size());
  return (ss.C * ss.A.partialPivLu().solve((E - I) * ss.B))(0) + ss.D;
}

// Closed form by partial fractions: A(s)/s = K_A/s + sum r_i/(s - p_i), r_i = N(p_i)/(p_i D'(p_i)).
double actuatorStepExact(double t) {
  auto roots = [](double b, double c) {  // s^2 + b s + c, complex pair
    const double re = -b / 2, im = std::sqrt(c - b * b / 4);
    return std::array<cd, 2>{cd(re, im), cd(re, -im)};
  };
  const auto r1 = roots(29.9, 1188), r2 = roots(135, 7090);
  const cd poles[] = {r1[0], r1[1], r2[0], r2[1]};
  auto N = [](cd s) { return 3.3e3 * (s * s + 5.35 * s + 2547.0); };
  auto dD = [](cd s) {  // d/ds [(s^2 + 29.9 s + 1188)(s^2 + 135 s + 7090)]
    return (2.0 * s + 29.9) * (s * s + 135.0 * s + 7090.0) + (s * s + 29.9 * s + 1188.0) * (2.0 * s + 135.0);
  };
  cd y = 3.3e3 * 2547.0 / (1188.0 * 7090.0);
  for (cd p : poles) y += N(p) / (p * dD(p)) * std::exp(p * t);
  return y.real();
}
}  // namespace

TEST(Filters, ActuatorStepResponseMatchesPartialFractions) {
  // Both sides are exact formulas evaluated in double; the matrix exponential (Pade 13 with scaling
  // and squaring) is accurate to ~1e-13 relative here, so 1e-9 absolute on a unit step is ample.
  // The raw companion form has entries from 1 to 1188*7090 = 8.4e6 and a state spread of ~omega^3;
  // its exponential (~22 squarings at t = 0.5 s) loses accuracy to ~1e-7 in y (notes §6, "badly
  // scaled"). Scaling its states z_k by 64^k is exact in floating point and gives the same system;
  // that must then agree, which shows the realisation itself is right.
  const StateSpace fac = makeActuator().realizeFactored();
  StateSpace comp = makeActuator().realizeCompanion();
  const Eigen::Vector4d T(1.0, 64.0, 4096.0, 262144.0);
  comp.A = T.asDiagonal().inverse() * comp.A * T.asDiagonal();
  comp.B = T.asDiagonal().inverse() * comp.B;
  comp.C = comp.C * T.asDiagonal();
  for (double t : {0.005, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 3.0}) {
    const double exact = actuatorStepExact(t);
    EXPECT_NEAR(stepResponse(fac, t), exact, 1e-9) << t;
    EXPECT_NEAR(stepResponse(comp, t), exact, 1e-9) << t;
  }
  // Relative degree 2: y(0) = 0 and y'(0) = C B = 0 in the realisation.
  EXPECT_EQ((fac.C * fac.B)(0), 0.0);
  EXPECT_NEAR(actuatorStepExact(0.0), 0.0, 1e-12);
  EXPECT_NEAR(actuatorStepExact(10.0), actuatorK_A, 1e-12);
}

TEST(Filters, TrimStateIsInputPerSection) {
  // Unit-DC-gain sections at trim for input u0: e* = u0 in each section, derivatives 0 (notes §6).
  const StateSpace fac = makeActuator().realizeFactored();
  const Eigen::VectorXd x = steadyState(fac, 0.3);
  EXPECT_NEAR(x(0), 0.3, 1e-15);
  EXPECT_NEAR(x(1), 0.0, 1e-15);
  EXPECT_NEAR(x(2), 0.3, 1e-15);
  EXPECT_NEAR(x(3), 0.0, 1e-15);
  EXPECT_NEAR((fac.C * x)(0), 0.3 * actuatorK_A, 1e-15);
}

TEST(Filters, LinearBlockEvaluatesStateSpace) {
  const StateSpace ss = makeF_N(NotchOption::C, constants()).realizeFactored();
  const LinearBlock blk(ss);
  ASSERT_EQ(blk.size(), 6);
  const double x[6] = {0.1, -0.2, 0.3, 0.05, -0.07, 0.9};
  double xdot[6];
  blk.derivative(x, 0.4, xdot);
  const Eigen::VectorXd ref = ss.A * Eigen::Map<const Eigen::VectorXd>(x, 6) + ss.B * 0.4;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(xdot[i], ref(i), 1e-15 * (1 + ss.A.row(i).cwiseAbs().sum()));
  EXPECT_NEAR(blk.output(x, 0.4), (ss.C * Eigen::Map<const Eigen::VectorXd>(x, 6))(0) + ss.D * 0.4, 1e-14);
  // Feed-through enters the output (F_rg Option 1).
  const LinearBlock rg(makeF_rg1(constants()).realizeFactored());
  const double z = 0.0;
  EXPECT_DOUBLE_EQ(rg.output(&z, 1.0), 10.0);
}

TEST(Filters, SeriesOrderAndProduct) {
  // series(a, b) realises b(s) a(s); check against the product transfer function with a feed-through.
  const TransferFunction a{{1.0, 0.5}, {1.0, 0.05}, 2.0}, b{{1.0}, {1.0, 0.3, 0.02}, 1.5};
  const StateSpace s = series(realize(a), realize(b));
  const TransferFunction ab = a * b;
  for (double w : logSpaced(1e-2, 1e3, 21))
    EXPECT_LT(relErr(frequencyResponse(s, w), a.eval(cd(0, w)) * b.eval(cd(0, w))), 1e-12) << w;
  EXPECT_LT(relErr(ab.eval(cd(0, 3.0)), a.eval(cd(0, 3.0)) * b.eval(cd(0, 3.0))), 1e-14);
}

TEST(Filters, BadParametersThrow) {
  FilterConstants c = constants();
  c.omega3 = 0;
  EXPECT_THROW(makeF_N(NotchOption::A, c), std::invalid_argument);
  c = constants();
  c.zeta2 = -0.1;
  EXPECT_THROW(makeF_N(NotchOption::B, c), std::invalid_argument);
  c = constants();
  c.omega_r2 = -5;
  EXPECT_THROW(makeF_rg1(c), std::invalid_argument);
  c = constants();
  c.omega9 = FilterConstants::unset;  // missing constant
  EXPECT_THROW(makeF_rg2(c), std::invalid_argument);
  c = constants();
  c.omega_a = -1;
  EXPECT_THROW(makeF_a(c), std::invalid_argument);
  c = constants();
  c.omega2 = 0;
  EXPECT_THROW(makeF_pg(c), std::invalid_argument);
  try {
    c = constants();
    c.omega4 = -1;
    makeF_N(NotchOption::C, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zeta4/omega4"), std::string::npos) << e.what();
  }
  // F_N Option A does not use zeta4: a bad unused constant is ignored.
  c = constants();
  c.zeta4 = -1;
  EXPECT_NO_THROW(makeF_N(NotchOption::A, c));
  EXPECT_THROW(realize({{1.0, 1.0, 1.0}, {1.0, 1.0}, 1.0}), std::invalid_argument);  // n > m
  EXPECT_THROW(realize({{2.0}, {1.0, 1.0}, 1.0}), std::invalid_argument);            // not B.38
  EXPECT_THROW(realize({{1.0}, {1.0, 0.0}, 1.0}), std::invalid_argument);            // B_m = 0
}

TEST(Filters, LinearBlockSumsInEigensOrder) {
  // The plain loops of LinearBlock replace A x + B u and C.dot(x) of Eigen; they sum in the same
  // order, so the values are the same bit for bit (the reference runs' results did not change).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int n = 0; n <= LinearBlock::kMaxStates; ++n)
    for (int rep = 0; rep < 200; ++rep) {
      StateSpace ss{Eigen::MatrixXd(n, n), Eigen::VectorXd(n), Eigen::RowVectorXd(n), N(rng)};
      for (int i = 0; i < n; ++i) {
        ss.B(i) = N(rng), ss.C(i) = N(rng);
        for (int j = 0; j < n; ++j) ss.A(i, j) = N(rng);
      }
      const LinearBlock blk(ss);
      Eigen::VectorXd x(n), ref(n), got(n);
      for (int i = 0; i < n; ++i) x(i) = N(rng);
      const double u = N(rng);
      ref.noalias() = ss.A.lazyProduct(x) + ss.B * u;
      blk.derivative(x.data(), u, got.data());
      const Eigen::VectorXd c = ss.C.transpose();
      ASSERT_TRUE(ref == got) << "n = " << n;
      ASSERT_EQ(blk.output(x.data(), u), c.dot(x) + ss.D * u) << "n = " << n;
    }
  EXPECT_THROW(LinearBlock(realize({{1.0}, std::vector<double>(LinearBlock::kMaxStates + 2, 1.0), 1.0})),
               std::invalid_argument);
}
