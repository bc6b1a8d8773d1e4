// Wind model, wind files and `lvsim wind` (issue 6). Hand values were computed separately (python,
// double precision) from the closed forms quoted next to them.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lvsim/cli/cmd_wind.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/wind_io.hpp"
#include "lvsim/model/wind.hpp"

using namespace lvsim;

namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kSrc = LVSIM_SOURCE_DIR;
const std::string kData = kSrc + "/tests/data/";

// Test construction data (not the shipped placeholders): h_ref = 12 km where W_env = 75 m/s.
SyntheticSpec testSpec(GustShape shape = GustShape::QuasiSquare) {
  SyntheticSpec s;
  s.envelope = Table1D({0, 5000, 10000, 12000, 15000, 20000, 30000}, {10, 40, 70, 75, 70, 40, 30});
  s.buildup = {Table1D({1000, 2000, 4000, 8000}, {20, 30, 40, 50}), 0.7};
  s.backoff = {Table1D({1000, 3000}, {15, 30}), 0.7};
  s.gust = {9.0, 300.0, shape, 50.0};
  return s;
}

// Independent implementation of the construction, for checks between knots.
double referenceSpeed(const SyntheticSpec& s, double h_ref, double h) {
  auto dW = [](const ShearTable& t, double dh) { return dh < 1000 ? t.dW(1000) * std::pow(dh / 1000, 0.7) : t.dW(dh); };
  const double c = h < h_ref ? s.envelope(h_ref) - dW(s.buildup, h_ref - h) : s.envelope(h_ref) - dW(s.backoff, h - h_ref);
  double g = 0, a = std::fabs(h - h_ref);
  if (a < 150) g = s.gust.shape == GustShape::OneMinusCos ? 4.5 * (1 - std::cos(2 * kPi * (h - h_ref + 150) / 300))
                                                           : (a <= 100 ? 9.0 : 9.0 * (150 - a) / 50);
  return std::min(std::max(c, 0.0), s.envelope(h)) + g;
}

ReferenceTrajectory syntheticTrajectory(Interp interp = Interp::Linear) {
  return readTrajectoryCsv(kData + "wind_trajectory_synthetic.csv", interp);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("lvsim_test_wind_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

// ---------------------------------------------------------------- synthetic profile

TEST(SyntheticWind, SpeedAtReferenceAltitudeIsEnvelopePlusGust) {
  const WindProfile p = syntheticProfile(testSpec(), 12000.0);
  EXPECT_DOUBLE_EQ(p.speedAt(12000.0), 75.0 + 9.0);  // h_ref is a knot: exact up to rounding
  const WindProfile r = reversedShearProfile(testSpec(), 12000.0);
  EXPECT_DOUBLE_EQ(r.speedAt(12000.0), 75.0);  // no gust in the reversed-shear case
}

TEST(SyntheticWind, BuildUpFollowsTableAndThinLayerLaw) {
  const WindProfile p = syntheticProfile(testSpec(), 12000.0);
  // Layers >= 1 km: DeltaW from the table (3 km interpolates 30..40 -> 35). Points are knots, beyond the gust.
  for (auto [dh, dW] : {std::pair{1000.0, 20.0}, {2000.0, 30.0}, {3000.0, 35.0}, {4000.0, 40.0}})
    EXPECT_NEAR(75.0 - p.speedAt(12000.0 - dh), dW, 1e-12) << dh;
  // Thin layers: 20 (dh/1 km)^0.7 = 6.48262638677, 10.5310576347, 15.5811182534 (python).
  for (auto [dh, dW] : {std::pair{200.0, 6.48262638677}, {400.0, 10.5310576347}, {700.0, 15.5811182534}})
    EXPECT_NEAR(75.0 - p.speedAt(12000.0 - dh), dW, 1e-10) << dh;
  // The law itself: doubling a thin layer multiplies the shear by 2^0.7; continuous at 1 km.
  const ShearTable& b = testSpec().buildup;
  EXPECT_NEAR(shearSpeedChange(b, 500) / shearSpeedChange(b, 250), std::pow(2.0, 0.7), 1e-14);
  EXPECT_NEAR(shearSpeedChange(b, 1000 - 1e-9), 20.0, 1e-9);
  // Back-off above h_ref: 15 at 1 km, 22.5 at 2 km (interpolated), 15 (0.1)^0.7 = 2.99289347245 at 100 m
  // (inside the gust plateau, so the gust's 9 m/s is added).
  EXPECT_NEAR(75.0 - p.speedAt(13000.0), 15.0, 1e-12);
  EXPECT_NEAR(75.0 - p.speedAt(14000.0), 22.5, 1e-12);
  EXPECT_NEAR(75.0 + 9.0 - p.speedAt(12100.0), 2.99289347245, 1e-10);
}

TEST(SyntheticWind, ProfileIsClippedByEnvelopeAndNeverExceedsIt) {
  const SyntheticSpec s = testSpec();
  const WindProfile p = syntheticProfile(s, 12000.0);
  // Far below h_ref 75 - 50 = 25 m/s exceeds the envelope (22 m/s at 2 km, 10 at the ground).
  EXPECT_DOUBLE_EQ(p.speedAt(2000.0), 22.0);
  EXPECT_DOUBLE_EQ(p.speedAt(0.0), 10.0);
  // Between knots the table matches the closed form to 0.02 m/s: the worst chord error is in the innermost
  // geometric gap (0.51 m) of the dh^0.7 cusp, 0.131 * 20 / 1000^0.7 * 0.51^0.7 = 0.013 m/s.
  for (double h = 0; h <= 30000; h += 7.3) {
    EXPECT_NEAR(p.speedAt(h), referenceSpeed(s, 12000.0, h), 0.02) << h;
    if (std::fabs(h - 12000) >= 150) {
      EXPECT_LE(p.speedAt(h), s.envelope(h) + 1e-12) << h;
    }
  }
}

TEST(SyntheticWind, GustAmplitudeThicknessAndShape) {
  const SyntheticSpec s = testSpec();
  const WindProfile p = syntheticProfile(s, 12000.0);
  auto base = [](double dh) { return 75.0 - (dh < 0 ? 20.0 : 15.0) * std::pow(std::fabs(dh) / 1000, 0.7); };
  // Quasi-square: plateau of 9 m/s to |dh| = 100, linear ramps to 0 at |dh| = 150 (thickness 300 m).
  for (double dh : {-150.0, -125.0, -100.0, -50.0, 50.0, 100.0, 125.0, 150.0, 175.0}) {
    const double g = std::fabs(dh) <= 100 ? 9.0 : std::fabs(dh) >= 150 ? 0.0 : 9.0 * (150 - std::fabs(dh)) / 50;
    EXPECT_NEAR(p.speedAt(12000 + dh) - base(dh), g, 1e-10) << dh;
  }
  // 1 - cos: 9 at the centre, 4.5 at |dh| = 75, 0 at the edges; those points are knots.
  const WindProfile c = syntheticProfile(testSpec(GustShape::OneMinusCos), 12000.0);
  for (auto [dh, g] : {std::pair{-150.0, 0.0}, {-75.0, 4.5}, {0.0, 9.0}, {75.0, 4.5}, {150.0, 0.0}})
    EXPECT_NEAR(c.speedAt(12000 + dh) - base(dh), g, 1e-10) << dh;
  EXPECT_DOUBLE_EQ(gustSpeed(s.gust, 0.0), 9.0);
  EXPECT_DOUBLE_EQ(gustSpeed(s.gust, 150.0), 0.0);
  // Quasi-square edges and ramp corners are slope breaks.
  for (double dh : {-150.0, -100.0, 100.0, 150.0})
    EXPECT_TRUE(std::binary_search(p.h_breaks.begin(), p.h_breaks.end(), 12000 + dh)) << dh;
}

TEST(SyntheticWind, ReversedShearFallsThroughReferenceAltitude) {
  const WindProfile r = reversedShearProfile(testSpec(), 12000.0);
  // Build-up table above h_ref, back-off below.
  EXPECT_NEAR(75.0 - r.speedAt(13000.0), 20.0, 1e-12);
  EXPECT_NEAR(75.0 - r.speedAt(14000.0), 30.0, 1e-12);
  EXPECT_NEAR(75.0 - r.speedAt(11000.0), 15.0, 1e-12);
  EXPECT_NEAR(75.0 - r.speedAt(11800.0), 15.0 * std::pow(0.2, 0.7), 1e-12);
}

TEST(SyntheticWind, RejectsBadConstructionData) {
  SyntheticSpec s = testSpec();
  EXPECT_THROW(syntheticProfile(s, 31000.0), std::invalid_argument);  // h_ref outside the envelope
  s.buildup.dW = Table1D({500, 2000}, {10, 30});                        // first knot not 1 km
  EXPECT_THROW(syntheticProfile(s, 12000.0), std::invalid_argument);
  s = testSpec();
  s.gust.ramp = 200.0;  // > thickness / 2
  EXPECT_THROW(syntheticProfile(s, 12000.0), std::invalid_argument);
}

// ---------------------------------------------------------------- triggers

TEST(WindTriggers, ReferenceAltitudeMovesWithTrigger) {
  // Trajectory h = 3 t^2, Mach = 6 t / 297, q = 35 kPa sin^2(pi t / 160), linear between 1 s knots.
  const ReferenceTrajectory tr = syntheticTrajectory();
  const SyntheticSpec s = testSpec();
  const double tM1 = triggerTime(tr, WindTrigger::Mach1, s, WindPlane::Pitch);
  const double tM2 = triggerTime(tr, WindTrigger::Mach2, s, WindPlane::Pitch);
  EXPECT_NEAR(tM1, 49.5, 1e-9);  // Mach is linear in t: the linear table is exact (CSV has 12 digits)
  EXPECT_NEAR(tM2, 99.0, 1e-9);
  // Linear altitude at 49.5 s: mean of 3*49^2 and 3*50^2 = 7351.5 m.
  EXPECT_NEAR(tr.altitude(tM1), 7351.5, 1e-6);
  EXPECT_NEAR(triggerTime(tr, WindTrigger::MaxQ, s, WindPlane::Pitch), 80.0, 1e-12);  // a knot

  // max dq/dt at t = 40 s. With a cubic q the spline's slope maximum is within 0.01 s: the q'' zero shifts
  // by about err(q'')/|q'''| ~ h^2/12 * (2 pi/160) = 3e-3 s for 1 s knots.
  const ReferenceTrajectory tc = syntheticTrajectory(Interp::Cubic);
  const double tQd = triggerTime(tc, WindTrigger::MaxQdot, s, WindPlane::Pitch);
  EXPECT_NEAR(tQd, 40.0, 0.01);
  const double hQd = tc.altitude(tQd), hM1 = tc.altitude(triggerTime(tc, WindTrigger::Mach1, s, WindPlane::Pitch));
  // h = 3 t^2: 4800 m at max qdot vs 7350.75 m at Mach 1 (spline of a quadratic, interior, tolerance
  // from dh/dt = 240 m/s times the 0.01 s timing tolerance).
  EXPECT_NEAR(hQd, 4800.0, 2.4);
  EXPECT_NEAR(hM1, 7350.75, 1e-3);
  EXPECT_GT(hM1 - hQd, 2500.0);
  // The profiles built at the two triggers touch the envelope at those altitudes.
  EXPECT_NEAR(syntheticProfile(s, hM1).speedAt(hM1), s.envelope(hM1) + 9.0, 1e-12);
  EXPECT_NEAR(syntheticProfile(s, hQd).speedAt(hQd), s.envelope(hQd) + 9.0, 1e-12);

  const ReferenceTrajectory slow = ReferenceTrajectory::fromColumns({0, 10}, {0, 100}, {0, 50}, {0, 0.5}, {0, 1}, {0, 0});
  EXPECT_THROW(triggerTime(slow, WindTrigger::Mach1, s, WindPlane::Pitch), std::invalid_argument);
}

TEST(WindTriggers, MaxQAlphaIsTheMaximumOfQTimesEnvelopeAlpha) {
  const ReferenceTrajectory tr = syntheticTrajectory();
  const SyntheticSpec s = testSpec();
  for (WindPlane plane : {WindPlane::Pitch, WindPlane::Yaw}) {
    const double t = triggerTime(tr, WindTrigger::MaxQAlpha, s, plane);
    auto qa = [&](double x) {
      const double w = s.envelope(tr.altitude(x)) + 9.0;
      const double a = plane == WindPlane::Pitch ? std::atan(w * std::cos(tr.chi_c(x)) / (tr.V(x) - w * std::sin(tr.chi_c(x))))
                                                 : std::atan(w / tr.V(x));
      return tr.q(x) * std::fabs(a);
    };
    // Brute force on a 1 ms grid: the golden-section result is no worse than the best grid point.
    double best = 0;
    for (double x = 1; x <= 160; x += 1e-3) best = std::max(best, qa(x));
    EXPECT_GE(qa(t), best * (1 - 1e-12));
    EXPECT_GT(t, 40.0);  // between max qdot and max q for this envelope
    EXPECT_LT(t, 80.0);
  }
}

// ---------------------------------------------------------------- alpha_w

namespace {
// Measured profile and trajectory of the hand computation (azimuth 72 deg).
WindExcitation handCase(WindPlane plane) {
  const WindProfile p = measuredProfile({0, 1000, 2000, 3000, 4000}, {5, 10, 20, 15, 30}, {270, 250, 300, 90, 200});
  const ReferenceTrajectory tr = ReferenceTrajectory::fromColumns(
      {0, 10, 20, 30, 40}, {0, 1000, 2000, 3000, 4000}, {0, 50, 100, 150, 200}, {0, 0.1, 0.2, 0.3, 0.4},
      {0, 1, 2, 3, 4}, {0, 0.2, 0.4, 0.6, 0.8});
  return WindExcitation(p, tr, plane, 72.0);
}
}  // namespace

TEST(AlphaW, PitchPlaneMatchesHandComputation) {
  // V_w = -S cos(theta - psi) (tailwind), alpha_w = atan(V_w cos chi / (V - V_w sin chi)); t = 15 s is
  // between knots: h 1500, V 75, chi 0.3, S 15, direction 275 (250 -> 300). t = 0: V = 0, alpha_w = pi/2.
  const WindExcitation w = handCase(WindPlane::Pitch);
  const std::vector<std::pair<double, double>> hand{
      {0, kPi / 2}, {10, 0.201233420282947}, {15, 0.183896260571457}, {30, -0.0743563780685304}, {40, 0.0687963549165197}};
  for (auto [t, a] : hand) EXPECT_NEAR(w.alphaW(t), a, 1e-13) << t;  // same closed form, rounding only
  EXPECT_NEAR(w.windComponent(1000.0), 9.99390827019096, 1e-12);
}

TEST(AlphaW, YawPlaneMatchesHandComputation) {
  // V_w = -S sin(theta - psi) (toward the right of track), alpha_w = atan(V_w / V).
  const WindExcitation w = handCase(WindPlane::Yaw);
  const std::vector<std::pair<double, double>> hand{
      {0, kPi / 2}, {10, -0.00697978599258696}, {15, 0.0779877307291655}, {30, -0.0308918689035459}, {40, -0.117655692827091}};
  for (auto [t, a] : hand) EXPECT_NEAR(w.alphaW(t), a, 1e-13) << t;
}

TEST(AlphaW, LiftoffLimitsAndSigns) {
  EXPECT_EQ(alphaWPitch(0, 0, 0), 0.0);  // calm at V = 0: zero, not NaN
  EXPECT_EQ(alphaWYaw(0, 0), 0.0);
  EXPECT_NEAR(alphaWPitch(-5, 0, 0), -kPi / 2, 1e-15);
  // Tailwind faster than the vehicle in horizontal flight: relative wind from behind (atan would flip).
  EXPECT_NEAR(alphaWPitch(10, 5, kPi / 2), kPi, 1e-15);
  // Small angles: alpha_w ~ V_w cos chi / V; a tailwind pitches positive, a headwind negative.
  EXPECT_GT(alphaWPitch(10, 400, 0.5), 0);
  EXPECT_LT(alphaWPitch(-10, 400, 0.5), 0);
  // Meteorological direction: a west wind (from 270) is a tailwind for an eastward flight; a north wind
  // blows to the right of an eastward track.
  EXPECT_NEAR(projectWind(10, 270, 90).downrange, 10, 1e-14);
  EXPECT_NEAR(projectWind(10, 270, 90).crossrange, 0, 1e-14);
  EXPECT_NEAR(projectWind(10, 0, 90).crossrange, 10, 1e-14);
  EXPECT_NEAR(projectWind(10, 90, 90).downrange, -10, 1e-14);
}

TEST(AlphaW, TableIncludesBreakpoints) {
  // Profile knots at 1000 m steps; h = 3 t^2 linear between 1 s knots: 1000 m is crossed at
  // 18 + (1000 - 972)/(1083 - 972) s (python: 18.2522522523).
  const ReferenceTrajectory tr = syntheticTrajectory();
  const WindExcitation w(measuredProfile({0, 1000, 2000}, {0, 10, 0}, {90, 90, 90}), tr, WindPlane::Pitch, 0.0);
  const std::vector<double> b = w.breakpoints();
  ASSERT_GE(b.size(), 3u);
  EXPECT_NEAR(b[1], 18.2522522523, 1e-9);
  const Table1D a = w.alphaWTable({0.0, 10.0, 20.0, 30.0});
  EXPECT_TRUE(std::find(a.x().begin(), a.x().end(), b[1]) != a.x().end());
  for (std::size_t i = 0; i < a.x().size(); ++i) EXPECT_DOUBLE_EQ(a.y()[i], w.alphaW(a.x()[i]));
  // The peak wind at 1000 m is represented exactly (the 10-20 s chord would cut it).
  EXPECT_DOUBLE_EQ(a(b[1]), w.alphaW(b[1]));
  EXPECT_THROW(WindExcitation(w.profile(), tr, WindPlane::Pitch), std::invalid_argument);  // no azimuth
}

// ---------------------------------------------------------------- measured-profile CSV

TEST(WindCsv, UnitConversions) {
  // ft = 0.3048 m, kt = 1852/3600 m/s, ft/s = 0.3048 m/s (exact definitions).
  const std::vector<std::tuple<std::string, double, std::string, double>> cases{
      {"m", 1.0, "m/s", 1.0}, {"km", 1000.0, "kt", 1852.0 / 3600}, {"ft", 0.3048, "ft/s", 0.3048}};
  for (const auto& [hu, hf, su, sf] : cases) {
    const std::string f = writeTemp("units.csv", "altitude[" + hu + "],speed[" + su + "],direction[deg]\n"
                                                 "0,0,0\n10,20,30\n20,40,50\n");
    const WindProfile p = readMeasuredWindCsv(f);
    EXPECT_DOUBLE_EQ(p.speed.x()[1], 10 * hf) << hu;
    EXPECT_DOUBLE_EQ(p.speedAt(10 * hf), 20 * sf) << su;
    EXPECT_DOUBLE_EQ(p.directionFromAt(10 * hf), 30.0);
  }
  // Trajectory units: km, kt, kPa, lbf/ft2 (4.4482216152605 N / 0.09290304 m^2 = 47.8802589804 Pa), deg.
  const std::string f = writeTemp("traj.csv", "t[s],altitude[km],V[kt],Mach,q[lbf/ft2],chi_c[deg]\n0,0,0,0,0,0\n1,2,10,0.5,100,90\n");
  const ReferenceTrajectory tr = readTrajectoryCsv(f);
  EXPECT_DOUBLE_EQ(tr.altitude(1), 2000.0);
  EXPECT_DOUBLE_EQ(tr.V(1), 10 * 1852.0 / 3600);
  EXPECT_NEAR(tr.q(1), 4788.02589804, 1e-7);
  EXPECT_DOUBLE_EQ(tr.chi_c(1), kPi / 2);
}

TEST(WindCsv, DirectionInterpolatesAcrossNorth) {
  const std::string f = writeTemp("north.csv", "# across north\naltitude[m],speed[m/s],direction[deg]\n0,10,359\n1000,10,1\n2000,10,350\n");
  const WindProfile p = readMeasuredWindCsv(f);
  EXPECT_NEAR(p.directionFromAt(250), 359.5, 1e-12);
  EXPECT_NEAR(std::fmod(p.directionFromAt(500), 360.0), 0.0, 1e-12);
  EXPECT_NEAR(p.directionFromAt(750), 0.5, 1e-12);
  EXPECT_NEAR(p.directionFromAt(1500), 355.5, 1e-12);  // 1 -> 350 also goes back through north
  // The component is continuous across north: no jump from the 359 -> 1 wrap.
  const double c1 = projectWind(10, p.directionFromAt(499.9), 0).downrange;
  const double c2 = projectWind(10, p.directionFromAt(500.1), 0).downrange;
  EXPECT_NEAR(c1, c2, 1e-6);
}

TEST(WindCsv, MalformedFilesGiveOneLineErrorsWithFileLineColumn) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"wind_missing_column.csv", ":2: direction: missing column"},
      {"wind_unknown_unit.csv", ":1: speed: unknown unit 'mph' (known: ft/s, kt, m/s)"},
      {"wind_nonmonotonic.csv", ":6: altitude: not strictly increasing (previous row 5)"},
      {"wind_nan.csv", ":3: speed: not a number 'nan'"},
      {"wind_bad_number.csv", ":3: direction: not a number '2O'"},
      {"wind_field_count.csv", ":3: expected 3 fields, found 2"},
      {"wind_direction_range.csv", ":3: direction: out of range"}};
  for (const auto& [name, expect] : cases) {
    const std::string file = kData + name;  // a lambda cannot capture a structured binding (C++17)
    const std::string msg = errorOf([&] { readMeasuredWindCsv(file); });
    EXPECT_EQ(msg.rfind(file + expect, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------- data file (TOML)

TEST(WindToml, ShippedPlaceholderFileReadsWithProvenance) {
  const SyntheticWindData d = readSyntheticWindFile(kSrc + "/configs/wind/msfc_synthetic_placeholder.toml");
  EXPECT_TRUE(d.placeholder);
  EXPECT_FALSE(d.placeholder_note.empty());
  for (const char* k : {"envelope.annual", "envelope.may_december", "shear.buildup", "shear.backoff",
                        "shear.thin_layer", "gust"}) {
    ASSERT_TRUE(d.provenance.count(k)) << k;
    EXPECT_FALSE(d.provenance.at(k).source.empty()) << k;
  }
  EXPECT_EQ(d.provenance.at("shear.thin_layer").grade, "S");
  EXPECT_DOUBLE_EQ(d.buildup.exponent, 0.7);
  EXPECT_DOUBLE_EQ(d.gust.amplitude, 9.0);
  const SyntheticSpec s = d.spec("may_december");
  EXPECT_DOUBLE_EQ(syntheticProfile(s, 12000).speedAt(12000), 61.0 + 9.0);  // table value at 12 km + gust
  EXPECT_NE(errorOf([&] { d.spec("winter"); }).find("no such envelope"), std::string::npos);
}

TEST(WindToml, BadDataFilesNameKeyAndLine) {
  const std::string good = [] {
    std::ifstream in(kSrc + "/configs/wind/msfc_synthetic_placeholder.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto i = s.find(from);
    EXPECT_NE(i, std::string::npos) << from;
    return s.replace(i, from.size(), to);
  };
  auto lineOf = [&](const std::string& text, const std::string& key) {
    return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find(key)), '\n'));
  };
  std::string t = replaced("shape = \"quasi_square\"", "shape = \"square\"");
  std::string f = writeTemp("bad1.toml", t);
  EXPECT_EQ(errorOf([&] { readSyntheticWindFile(f); }).rfind(f + ":" + lineOf(t, "shape = \"square\"") + ": gust.shape: unknown shape", 0), 0u);
  t = replaced("grade = \"S\"", "grade = \"X\"");
  f = writeTemp("bad2.toml", t);
  EXPECT_NE(errorOf([&] { readSyntheticWindFile(f); }).find(": shear.thin_layer.provenance.grade: unknown grade 'X'"), std::string::npos);
  t = replaced("thickness_km     = [1.0, 2.0", "thickness_km     = [0.5, 2.0");
  f = writeTemp("bad3.toml", t);
  EXPECT_NE(errorOf([&] { readSyntheticWindFile(f); }).find("first layer thickness must be 1 km"), std::string::npos);
  t = replaced("amplitude_mps = 9.0", "amplitude_mps = nan");
  f = writeTemp("bad4.toml", t);
  EXPECT_EQ(errorOf([&] { readSyntheticWindFile(f); }).rfind(f + ":" + lineOf(t, "amplitude_mps = nan") + ": gust.amplitude_mps: must be finite", 0), 0u);
  t = replaced("[gust]\nprovenance = { source = \"saturn-v", "[gust]\nprov = { source = \"saturn-v");
  f = writeTemp("bad5.toml", t);
  EXPECT_NE(errorOf([&] { readSyntheticWindFile(f); }).find("gust.prov: unknown key"), std::string::npos);
}

TEST(WindToml, CaseTableChoosesProfile) {
  const std::string caseFile = kSrc + "/configs/case.toml";  // only its directory is used
  const toml::table w = toml::parse(
      "kind = \"synthetic\"\nprofile = \"wind/msfc_synthetic_placeholder.toml\"\nenvelope = \"annual\"\n"
      "trigger = \"mach1\"\nplane = \"yaw\"\n");
  const WindCase c = parseWindCase(w, caseFile);
  EXPECT_EQ(c.profile_file, kSrc + "/configs/wind/msfc_synthetic_placeholder.toml");
  EXPECT_EQ(c.trigger, WindTrigger::Mach1);
  EXPECT_EQ(c.plane, WindPlane::Yaw);
  const ReferenceTrajectory tr = syntheticTrajectory();
  const WindSetup s = buildWindSetup(readWindSpec(c), &tr);
  EXPECT_NEAR(s.t_ref, 49.5, 1e-9);
  EXPECT_NEAR(s.h_ref, 7351.5, 1e-6);
  EXPECT_TRUE(s.placeholder);
  // Annual envelope at 7351.5 m: 42 + 13 * 1351.5 / 2000 = 50.78475 m/s, plus the 9 m/s gust.
  EXPECT_NEAR(s.profile.speedAt(s.h_ref), 50.78475 + 9.0, 1e-10);
  const toml::table bad = toml::parse("kind = \"measured\"\nprofile = \"x.csv\"\n");
  EXPECT_NE(errorOf([&] { parseWindCase(bad, caseFile); }).find("wind.azimuth_deg: required"), std::string::npos);
  const toml::table bad2 = toml::parse("kind = \"synthetic\"\nprofile = \"x.toml\"\ntrigger = \"max_qbar\"\n");
  EXPECT_NE(errorOf([&] { parseWindCase(bad2, caseFile); }).find(":3: wind.trigger: unknown wind trigger"), std::string::npos);
}

// ---------------------------------------------------------------- lvsim wind

TEST(WindCommand, WritesAlphaWAndProfileCsv) {
  const std::string out = (std::filesystem::temp_directory_path() / "lvsim_test_wind_alpha.csv").string();
  auto run = [](std::vector<std::string> args) {
    CLI::App app;
    addWindCommand(app);
    std::vector<std::string> rev(args.rbegin(), args.rend());
    app.parse(rev);  // CLI11 takes the arguments reversed
  };
  run({"wind", "--profile", kSrc + "/configs/wind/example_measured_synthetic.csv", "--azimuth", "72.058",
       "--plane", "yaw", "--trajectory", kData + "wind_trajectory_synthetic.csv", "--dt", "10", "-o", out});
  std::ifstream in(out);
  std::string line, header;
  while (std::getline(in, line) && line[0] == '#') {}
  header = line;
  EXPECT_EQ(header, "t[s],altitude[m],V[m/s],chi_c[deg],V_w[m/s],alpha_w[rad],alpha_w[deg]");
  // Each row's alpha_w equals atan2(V_w, V) of its own columns (yaw plane).
  int rows = 0;
  while (std::getline(in, line)) {
    double v[7];
    char comma;
    std::istringstream ss(line);
    ss >> v[0];
    for (int k = 1; k < 7; ++k) ss >> comma >> v[k];
    EXPECT_NEAR(v[5], std::atan2(v[4], v[2]), 1e-11) << line;
    ++rows;
  }
  EXPECT_GT(rows, 17);  // 0..160 s every 10 s, plus the profile-knot breakpoints
  const std::string prof = (std::filesystem::temp_directory_path() / "lvsim_test_wind_profile.csv").string();
  run({"wind", "--profile", kSrc + "/configs/wind/msfc_synthetic_placeholder.toml", "--h-ref-km", "12", "-o", prof});
  std::ifstream pin(prof);
  while (std::getline(pin, line) && line[0] == '#') {}
  EXPECT_EQ(line, "altitude[m],speed[m/s]");
  EXPECT_THROW(run({"wind", "--profile", kData + "wind_nan.csv", "--azimuth", "0"}), CLI::RuntimeError);
}
