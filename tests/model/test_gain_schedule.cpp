#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lvsim/model/gain_schedule.hpp"

using namespace lvsim;

namespace {

// A full schedule with every piece distinct; times 10..90 s, ramps deliberately discontinuous.
GainScheduleParams full() {
  GainScheduleParams p;
  p.a_o = 1.0; p.a_o1 = 1.5; p.m_1 = 0.01; p.a_o2 = 0.8; p.a_o3 = 0.2; p.m_2 = 0.005; p.a_o4 = 0.6;
  p.K_N = 1.0; p.K_N1 = 1.2; p.K_N2 = 0.9;
  p.a_1 = 0.7; p.a_11 = 0.5; p.a_12 = 0.3;
  p.g_20 = 0.001; p.m_3 = 0.0001; p.g_21 = 0.004; p.g_22 = 0.02; p.m_4 = 0.0002;
  p.g_3 = 1e-4; p.g_31 = 2e-4; p.g_32 = 3e-4;
  p.g_4 = 1e-3; p.g_41 = 2e-3; p.g_42 = 3e-3;
  p.TGC1 = 10; p.TGC2 = 20; p.TGC3 = 30; p.TGC4 = 60; p.TGC5 = 15; p.TGC6 = 45; p.TGC7 = 40;
  p.TGC8 = 50; p.TGC9 = 90;
  return p;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x.find(s) != std::string::npos) return true;
  return false;
}

// Expected values are the printed formulas evaluated in the test; affine pieces in double are exact
// to a few ulps of |c0| + |c1 t| <= 2, hence 1e-15.
constexpr double tol = 1e-15;

}  // namespace

TEST(GainSchedule, EachPieceOfA0AsPrinted) {
  const GainSchedule s(full());
  EXPECT_NEAR(s.evaluate(0).a0, 1.0, tol);
  EXPECT_NEAR(s.evaluate(9.9).a0, 1.0, tol);
  EXPECT_NEAR(s.evaluate(10).a0, 1.5 - 0.01 * 10, tol);   // a_o1 - m_1 t, absolute t
  EXPECT_NEAR(s.evaluate(15).a0, 1.5 - 0.01 * 15, tol);
  EXPECT_NEAR(s.evaluate(20).a0, 0.8, tol);
  EXPECT_NEAR(s.evaluate(35).a0, 0.2 + 0.005 * 35, tol);  // a_o3 + m_2 t
  EXPECT_NEAR(s.evaluate(60).a0, 0.6, tol);
  EXPECT_NEAR(s.evaluate(1e4).a0, 0.6, tol);
}

TEST(GainSchedule, LeftAndRightValuesAtEachBreakpoint) {
  const GainSchedule s(full());
  struct B { double t, left, right; };
  for (const B& b : {B{10, 1.0, 1.4}, B{20, 1.3, 0.8}, B{30, 0.8, 0.35}, B{60, 0.5, 0.6}}) {
    EXPECT_NEAR(s.leftLimit(b.t).a0, b.left, tol) << b.t;
    EXPECT_NEAR(s.evaluate(b.t).a0, b.right, tol) << b.t;
  }
  for (const B& b : {B{15, 0.7, 0.5}, B{45, 0.5, 0.3}}) {
    EXPECT_NEAR(s.leftLimit(b.t).a1, b.left, tol) << b.t;
    EXPECT_NEAR(s.evaluate(b.t).a1, b.right, tol) << b.t;
  }
  EXPECT_NEAR(s.leftLimit(15).K_N, 1.0, tol);
  EXPECT_NEAR(s.evaluate(15).K_N, 1.2, tol);
  EXPECT_NEAR(s.leftLimit(45).K_N, 1.2, tol);
  EXPECT_NEAR(s.evaluate(45).K_N, 0.9, tol);
  EXPECT_NEAR(s.leftLimit(50).g3, 1e-4, 1e-19);
  EXPECT_NEAR(s.evaluate(50).g3, 2e-4, 1e-19);
  EXPECT_NEAR(s.leftLimit(90).g4, 2e-3, 1e-18);
  EXPECT_NEAR(s.evaluate(90).g4, 3e-3, 1e-18);
  // Gains that do not switch at a breakpoint are equal on both sides.
  EXPECT_EQ(s.leftLimit(30).a1, s.evaluate(30).a1);
  EXPECT_EQ(s.leftLimit(15).a0, s.evaluate(15).a0);
}

TEST(GainSchedule, G2WindowIsTGC1ToTGC4) {
  const GainSchedule s(full());
  EXPECT_EQ(s.evaluate(9.999).g2, 0.0);
  EXPECT_NEAR(s.evaluate(10).g2, 0.001 + 0.0001 * 10, 1e-18);  // g_20 + m_3 t
  EXPECT_NEAR(s.leftLimit(20).g2, 0.001 + 0.0001 * 20, 1e-18);
  EXPECT_NEAR(s.evaluate(20).g2, 0.004, 1e-18);                 // g_21
  EXPECT_NEAR(s.evaluate(39.9).g2, 0.004, 1e-18);
  EXPECT_NEAR(s.evaluate(40).g2, 0.02 - 0.0002 * 40, 1e-18);    // g_22 - m_4 t
  EXPECT_NEAR(s.leftLimit(60).g2, 0.02 - 0.0002 * 60, 1e-18);
  EXPECT_EQ(s.evaluate(60).g2, 0.0);
  EXPECT_EQ(s.evaluate(1e3).g2, 0.0);
}

TEST(GainSchedule, A2IsConstantOrTracksA0) {
  GainScheduleParams p = full();
  p.a_2 = 0.25;
  EXPECT_EQ(GainSchedule(p).evaluate(35).a2, 0.25);
  p.a2_equals_a0 = true;
  const GainSchedule s(p);
  EXPECT_EQ(s.evaluate(35).a2, s.evaluate(35).a0);
  EXPECT_EQ(s.leftLimit(30).a2, 0.8);
  EXPECT_TRUE(contains(s.jumps(), "a_2 (= a_o) jumps 0.8 -> 0.35"));
}

TEST(GainSchedule, BreakpointsSortedUniqueFinite) {
  GainScheduleParams p = full();
  p.TGC3 = p.TGC2;  // coincident: reported once
  p.TGC9 = GainScheduleParams::never;
  const std::vector<double> expect = {10, 15, 20, 40, 45, 50, 60};
  EXPECT_EQ(GainSchedule(p).breakpoints(), expect);
  EXPECT_TRUE(GainSchedule(GainScheduleParams{}).breakpoints().empty());
}

TEST(GainSchedule, JumpsReportsDiscontinuitiesOnly) {
  GainScheduleParams p = full();
  // Make a_o continuous at TGC1 (a_o1 - m_1 TGC1 = a_o, with rounding) and g_2 at TGC2 and TGC4.
  p.a_o1 = p.a_o + p.m_1 * p.TGC1;
  p.g_21 = p.g_20 + p.m_3 * p.TGC2;
  p.g_22 = p.m_4 * p.TGC4;
  const std::vector<std::string> j = GainSchedule(p).jumps();
  EXPECT_FALSE(contains(j, "TGC1): a_o"));
  EXPECT_FALSE(contains(j, "TGC2): g_2"));
  EXPECT_FALSE(contains(j, "TGC4): g_2"));
  EXPECT_TRUE(contains(j, "t = 10 s (TGC1): g_2 jumps 0 -> 0.002"));
  EXPECT_TRUE(contains(j, "t = 20 s (TGC2): a_o jumps 0.9 -> 0.8"));
  EXPECT_TRUE(contains(j, "t = 15 s (TGC5): a_1 jumps 0.7 -> 0.5"));
  EXPECT_TRUE(contains(j, "t = 15 s (TGC5): K_N jumps 1 -> 1.2"));
  EXPECT_TRUE(contains(j, "t = 50 s (TGC8): g_3 jumps"));
  EXPECT_TRUE(contains(j, "t = 90 s (TGC9): g_4 jumps"));
  // Counted: a_o at TGC2..4 (3), g_2 at TGC1, TGC7 (2), a_1 and K_N at TGC5, TGC6 (4), g_3 and g_4
  // at TGC8, TGC9 (4).
  EXPECT_EQ(j.size(), 13u);
  // A continuous ramp whose rounding leaves a 1-ulp step: a_o1 - m_1 TGC1 - a_o = 1.1e-16 here.
  GainScheduleParams r;
  r.a_o = 0.9; r.m_1 = 0.003; r.TGC1 = 105; r.a_o1 = r.a_o + r.m_1 * r.TGC1;
  r.a_o2 = r.a_o3 = r.a_o4 = r.a_o1 - r.m_1 * 200; r.TGC2 = r.TGC3 = r.TGC4 = r.TGC7 = 200;
  const GainSchedule g(r);
  ASSERT_NE(g.evaluate(105).a0, g.leftLimit(105).a0);  // the premise: rounding did leave a step
  EXPECT_TRUE(g.jumps().empty()) << g.jumps().front();
}

TEST(GainSchedule, ValidationNamesTheViolatedPair) {
  auto message = [](GainScheduleParams p) -> std::string {
    try {
      GainSchedule s(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  GainScheduleParams p = full();
  p.TGC2 = 5;
  EXPECT_NE(message(p).find("TGC1 = 10 s must be <= TGC2 = 5 s"), std::string::npos) << message(p);
  p = full();
  p.TGC7 = 15;
  EXPECT_NE(message(p).find("TGC2 = 20 s must be <= TGC7 = 15 s"), std::string::npos) << message(p);
  p = full();
  p.TGC7 = 70;
  EXPECT_NE(message(p).find("TGC7 = 70 s must be <= TGC4 = 60 s"), std::string::npos) << message(p);
  p = full();
  p.TGC6 = 14;
  EXPECT_NE(message(p).find("TGC5 = 15 s must be <= TGC6 = 14 s"), std::string::npos) << message(p);
  p = full();
  p.TGC8 = 95;
  EXPECT_NE(message(p).find("TGC8 = 95 s must be <= TGC9 = 90 s"), std::string::npos) << message(p);
  p = full();
  p.TGC3 = 65;
  EXPECT_NE(message(p).find("TGC3 = 65 s must be <= TGC4 = 60 s"), std::string::npos) << message(p);
  p = full();
  p.TGC5 = NAN;
  EXPECT_NE(message(p).find("TGC5 = nan"), std::string::npos) << message(p);
  p = full();
  p.m_2 = INFINITY;
  EXPECT_NE(message(p).find("m_2 = inf is not finite"), std::string::npos) << message(p);
  EXPECT_EQ(message(full()), "");
}

TEST(GainSchedule, StepScheduleAS506) {
  // AS-506 S-IC pitch (TN D-5869 Table 3): a0/a1 = 0.9/0.69 -> 0.45/0.44 at 105 s -> 0.32/0.30 at 130 s.
  const GainScheduleParams p = stepSchedule({{105, 130}, {0.9, 0.45, 0.32}}, {{105, 130}, {0.69, 0.44, 0.30}});
  EXPECT_EQ(p.TGC1, 105);
  EXPECT_EQ(p.TGC2, 130);
  EXPECT_EQ(p.TGC5, 105);
  EXPECT_EQ(p.TGC6, 130);
  EXPECT_EQ(p.m_1, 0.0);
  EXPECT_EQ(p.m_2, 0.0);
  const GainSchedule s(p);
  struct V { double t, a0, a1; };
  for (const V& v : {V{0, 0.9, 0.69}, V{104.999, 0.9, 0.69}, V{105, 0.45, 0.44}, V{129.999, 0.45, 0.44},
                     V{130, 0.32, 0.30}, V{160, 0.32, 0.30}}) {
    EXPECT_EQ(s.evaluate(v.t).a0, v.a0) << v.t;
    EXPECT_EQ(s.evaluate(v.t).a1, v.a1) << v.t;
    EXPECT_EQ(s.evaluate(v.t).K_N, 1.0) << v.t;
    EXPECT_EQ(s.evaluate(v.t).g2, 0.0) << v.t;
  }
  EXPECT_EQ(s.breakpoints(), (std::vector<double>{105, 130}));
  EXPECT_EQ(s.jumps().size(), 4u);  // a_o and a_1 at each switch
  EXPECT_TRUE(contains(s.jumps(), "t = 105 s (TGC1=TGC5): a_o jumps 0.9 -> 0.45"));
  EXPECT_TRUE(contains(s.jumps(), "t = 130 s (TGC2=TGC6): a_1 jumps 0.44 -> 0.3"));
}

TEST(GainSchedule, StepScheduleFourSwitchesAndErrors) {
  const GainSchedule s(stepSchedule({{10, 20, 30, 40}, {5, 4, 3, 2, 1}}, {{}, {0.5}}, {{}, {2.0}}));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(s.evaluate(5.0 + 10 * k).a0, 5.0 - k) << k;
  EXPECT_EQ(s.evaluate(100).K_N, 2.0);
  EXPECT_THROW(stepSchedule({{10}, {1, 2, 3}}, {{}, {1}}), std::invalid_argument);                // sizes
  EXPECT_THROW(stepSchedule({{1, 2, 3, 4, 5}, {1, 2, 3, 4, 5, 6}}, {{}, {1}}), std::invalid_argument);  // > 4
  EXPECT_THROW(stepSchedule({{}, {1}}, {{1, 2, 3}, {1, 2, 3, 4}}), std::invalid_argument);        // > 2
  EXPECT_THROW(stepSchedule({{20, 10}, {1, 2, 3}}, {{}, {1}}), std::invalid_argument);            // order
  EXPECT_THROW(stepSchedule({{}, {1}}, {{10}, {1, 2}}, {{20}, {1, 2}}), std::invalid_argument);   // K_N times
}
