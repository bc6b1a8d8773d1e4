#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "lvsim/model/slosh.hpp"
#include "support/quadrature.hpp"

using lvsim::kXi1;
using lvsim::sloshModel;
using lvsim::SloshParameters;
using lvsim::SloshTank;

namespace {

using lvsim::test::gauss;

const SloshTank kTank{5.0, 20.0, 20.0, 1141.0};  // R, length, x_bottom, rho (LOX)

}  // namespace

TEST(Slosh, Xi1IsFirstRootOfJ1Prime) {
  // J1'(x) = (J0(x) - J2(x)) / 2; J1' changes sign there (J1 has its first maximum).
  const auto j1p = [](double x) { return 0.5 * (std::cyl_bessel_j(0.0, x) - std::cyl_bessel_j(2.0, x)); };
  EXPECT_NEAR(j1p(kXi1), 0, 1e-15);
  EXPECT_GT(j1p(kXi1 - 0.1), 0);
  EXPECT_LT(j1p(kXi1 + 0.1), 0);
}

TEST(Slosh, HandComputedCase) {
  // R = 5 m, h = 7.5 m, a = 12 m/s^2, rho = 1141 kg/m^3, x_bottom = 20 m; worked with /usr/bin/python3
  // (scipy.special.jnp_zeros(1, 1) = 1.841183781340659 = xi_1, xi_1^2 - 1 = 2.389957716672):
  //   m_F = rho pi R^2 h = 213937.5 pi           = 672104.4783274 kg
  //   u = xi_1 h / R = 1.5 xi_1                  = 2.761775672011, tanh u = 0.9920484457399
  //   omega_1^2 = (a xi_1 / R) tanh u = 4.418841075218 * tanh u = 4.383704420641 rad^2/s^2
  //   omega_1                                    = 2.093729786921 rad/s (0.3332 Hz)
  //   m_1 / m_F = 2 tanh u / (u (xi_1^2 - 1))    = 0.3005967353396, m_1 = 202032.4119923 kg
  //   H_1 = h/2 - (2R/xi_1) tanh(u/2) = 3.75 - 5.431288338157 * 0.8811499211764 = -1.035779291054 m
  //   x_s = x_bottom + h/2 + H_1                 = 22.71422070895 m
  //   m_0 = m_F - m_1 = 470072.066335 kg, x_0 = (m_F 23.75 - m_1 x_s) / m_0 = 24.1951678869 m
  // Tolerance 1e-10 relative: the pasted numbers carry 12-13 digits.
  const SloshParameters s = sloshModel(kTank, 7.5, 12.0);
  EXPECT_NEAR(s.m_F / 672104.4783274 - 1, 0, 1e-10);
  EXPECT_NEAR(s.omega_1 / 2.093729786921 - 1, 0, 1e-10);
  EXPECT_NEAR(s.m_1 / 202032.4119923 - 1, 0, 1e-10);
  EXPECT_NEAR(s.H_1 / -1.035779291054 - 1, 0, 1e-10);
  EXPECT_NEAR(s.x_s / 22.71422070895 - 1, 0, 1e-10);
  EXPECT_NEAR(s.m_0 / 470072.066335 - 1, 0, 1e-10);
  EXPECT_NEAR(s.x_0 / 24.1951678869 - 1, 0, 1e-10);
  EXPECT_DOUBLE_EQ(s.x_liquid_cg, 23.75);
}

TEST(Slosh, DeepTankLimit) {
  // h/R = 20: tanh(xi_1 h/R) = 1 - 2e-32, so the deep-tank forms hold to roundoff:
  // m_1/m_F = 2/(xi_1 (xi_1^2 - 1)) R/h = 0.45450 R/h, omega_1^2 = a xi_1 / R, H_1 = h/2 - 2R/xi_1.
  SloshTank deep = kTank;
  deep.length = 200;
  const double h = 100, a = 9.8;
  const SloshParameters s = sloshModel(deep, h, a);
  const double ratio = 2 / (kXi1 * (kXi1 * kXi1 - 1));
  EXPECT_NEAR(ratio, 0.4545, 1e-4);
  EXPECT_NEAR(s.m_1 / s.m_F / (ratio * deep.R / h) - 1, 0, 1e-14);
  EXPECT_NEAR(s.omega_1 * s.omega_1 / (a * kXi1 / deep.R) - 1, 0, 1e-14);
  EXPECT_NEAR(s.H_1 - (h / 2 - 2 * deep.R / kXi1), 0, 1e-12);
}

TEST(Slosh, TotalCentreOfGravityPreserved) {
  // Exact identity up to roundoff; shallow to deep, including H_1 < 0 and > 0.
  for (double h : {0.01, 0.5, 3.0, 7.5, 12.0, 20.0}) {
    const SloshParameters s = sloshModel(kTank, h, 15.0);
    EXPECT_NEAR(s.m_0 + s.m_1, s.m_F, 1e-12 * s.m_F);
    EXPECT_NEAR(s.m_0 * s.x_0 + s.m_1 * s.x_s, s.m_F * s.x_liquid_cg, 1e-12 * s.m_F * s.x_liquid_cg)
        << "h " << h;
    EXPECT_GT(s.m_0, 0);
  }
}

TEST(Slosh, SloshMassStationMatchesHydrodynamicMoment) {
  // Independent check of H_1 from the first-mode pressure field p ~ J1(xi_1 r/R) cos(theta)
  // cosh(xi_1 z/R) (z above the bottom). Its lateral force acts at the height z_F = (wall moment +
  // bottom moment) / wall force. A spring-mass at x_s whose weight m_1 a is carried at its lateral
  // offset Y_s (the seed's U_t m_s coupling) loads the tank like a force at x_s + a / omega_1^2, so
  // the model is consistent iff x_s + a / omega_1^2 = x_bottom + z_F. Quadrature error << 1e-12.
  for (double h : {2.0, 7.5, 19.0}) {
    const double R = kTank.R, a = 12.0, J1 = std::cyl_bessel_j(1.0, kXi1);
    const double force = M_PI * R * J1 * gauss([&](double z) { return std::cosh(kXi1 * z / R); }, 0, h, 40);
    const double wall =
        M_PI * R * J1 * gauss([&](double z) { return z * std::cosh(kXi1 * z / R); }, 0, h, 40);
    const double bottom =
        M_PI * gauss([&](double r) { return std::cyl_bessel_j(1.0, kXi1 * r / R) * r * r; }, 0, R, 40);
    const SloshParameters s = sloshModel(kTank, h, a);
    EXPECT_NEAR(s.x_s + a / (s.omega_1 * s.omega_1), kTank.x_bottom + (wall + bottom) / force, 1e-12 * h)
        << "h " << h;
  }
}

TEST(Slosh, FillHelperAndEmptyTank) {
  const double h = lvsim::liquidHeight(kTank, 5e5);
  EXPECT_NEAR(h, 5e5 / (1141.0 * M_PI * 25.0), 1e-12);
  EXPECT_NEAR(lvsim::sloshModelFromMass(kTank, 5e5, 12.0).m_F, 5e5, 1e-9);
  for (double e : {0.0, -0.3}) {
    const SloshParameters s = sloshModel(kTank, e, 12.0);
    EXPECT_EQ(s.m_F, 0);
    EXPECT_EQ(s.m_1, 0);
    EXPECT_EQ(s.m_0, 0);
    EXPECT_EQ(s.x_s, kTank.x_bottom);
  }
  EXPECT_EQ(lvsim::sloshModelFromMass(kTank, 0.0, 12.0).m_1, 0);
  // Continuity at the empty end: m_1 / m_F -> 2 / (xi_1^2 - 1) = 0.837 and omega_1 -> 0 as h -> 0.
  const SloshParameters thin = sloshModel(kTank, 1e-6, 12.0);
  EXPECT_NEAR(thin.m_1 / thin.m_F, 2 / (kXi1 * kXi1 - 1), 1e-9);
  EXPECT_LT(thin.omega_1, 1e-2);
}

TEST(Slosh, RejectsBadInput) {
  const auto throwsWith = [](const std::function<void()>& f, const std::string& what) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  throwsWith([] { sloshModel(kTank, 20.5, 12.0); }, "overfull");
  throwsWith([] { lvsim::liquidHeight(kTank, 1141.0 * M_PI * 25.0 * 21.0); }, "overfull");
  throwsWith([] { lvsim::liquidHeight(kTank, -1.0); }, "liquid mass");
  throwsWith([] { sloshModel(kTank, 5.0, 0.0); }, "axial acceleration");
  throwsWith([] { sloshModel(kTank, NAN, 10.0); }, "height is not finite");
  throwsWith([] { sloshModel(SloshTank{0.0, 20.0, 0.0, 1000.0}, 5.0, 10.0); }, "radius R");
  throwsWith([] { sloshModel(SloshTank{5.0, -1.0, 0.0, 1000.0}, 5.0, 10.0); }, "length");
  throwsWith([] { sloshModel(SloshTank{5.0, 20.0, 0.0, 0.0}, 5.0, 10.0); }, "density");
}

TEST(Slosh, SanityAgainstAs506EstimateTable) {
  // saturn-v-as506-data.md section 4.3, t = 0.3 s, S-IC fuel (RP-1, 820 kg/m^3), a = 11.85 m/s^2,
  // R = 5.029 m, column bottom STA 282 in: the table gives f = 0.33 Hz, m_s = 149 t, STA 461 in.
  // Its slosh station implies h = 9.705 m (m_F = 632.3 t, solved with python brentq); this model
  // then gives m_s = 148.7 t and f = 0.3312 Hz, matching the rounded table. (LOX, bottom STA 826,
  // STA 1240: h = 15.95 m, m_F = 1445.7 t, m_s = 207.2 t (table 207), f = 0.3315 Hz (0.33).)
  // Loose bounds: the table's rounding (0.005 Hz, 0.5 t). The station is not checked: h was
  // inferred from it.
  const double inch = 0.0254;
  const SloshTank rp1{5.029, 15.0, 282 * inch, 820.0};
  const SloshParameters s = sloshModel(rp1, 9.705, 11.85);
  EXPECT_NEAR(s.omega_1 / (2 * M_PI), 0.33, 0.005);
  EXPECT_NEAR(s.m_1 / 1e3, 149, 0.5);
}
