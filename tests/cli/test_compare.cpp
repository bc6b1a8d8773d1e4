// lvsim compare: metrics against closed forms on synthetic run files written to the run-file schema
// (RUNFILE.md: /trajectory with scale time, ddt_<state>, is_event_sample int8, flags; /events with
// t and kind int32 + CF flag attributes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "lvsim/cli/cmd_compare.hpp"
#include "lvsim/io/compare.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"

namespace fs = std::filesystem;
using namespace lvsim;

namespace {

const std::vector<std::int32_t> kCodes = {0, 1, 2, 3, 4, 5};
const char* const kMeanings = "stick_pos stick_neg graze release aero_switch breakpoint";

struct Var {
  std::vector<double> y, dydt;  // dydt empty: no ddt_ dataset
  std::string units = "rad";
};

struct SynthRun {
  std::vector<double> t;
  std::vector<std::int8_t> is_event;
  std::map<std::string, Var> vars;
  std::vector<double> event_t;
  std::vector<std::int32_t> event_kind;
  std::vector<std::int32_t> codes = kCodes;  // flag_values of /events/kind
  std::string meanings = kMeanings;
};

// Samples t0, t0+h, ... up to t1 (inclusive within h/2); event pairs at each time in `events`.
SynthRun grid(double t0, double t1, double h, const std::vector<double>& events = {}) {
  SynthRun r;
  std::vector<double> ts;
  for (std::size_t i = 0; t0 + static_cast<double>(i) * h <= t1 + 0.5 * h; ++i)
    ts.push_back(t0 + static_cast<double>(i) * h);
  std::size_t k = 0;
  for (double t : ts) {
    for (; k < events.size() && events[k] <= t; ++k) {
      if (events[k] == t) continue;  // handled below as a grid point
      r.t.insert(r.t.end(), {events[k], events[k]});
      r.is_event.insert(r.is_event.end(), {1, 1});
    }
    const bool pair = std::find(events.begin(), events.end(), t) != events.end();
    r.t.insert(r.t.end(), pair ? 2 : 1, t);
    r.is_event.insert(r.is_event.end(), pair ? 2 : 1, pair ? 1 : 0);
  }
  return r;
}

// y(t) on the grid; at an event pair the before sample takes f(t, false), the after one f(t, true).
void addVar(SynthRun& r, const std::string& name, const std::function<double(double, bool)>& f,
            const std::function<double(double, bool)>& dfdt = nullptr) {
  Var v;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const bool after = r.is_event[i] != 0 && i > 0 && r.t[i - 1] == r.t[i];
    v.y.push_back(f(r.t[i], after));
    if (dfdt) v.dydt.push_back(dfdt(r.t[i], after));
  }
  r.vars[name] = v;
}

void write(const SynthRun& r, const std::string& path, bool withTrajectory = true) {
  H5Writer w(path);
  w.setStringAttr("/", "integrator", "rkg");
  if (withTrajectory) {
    w.writeScale("trajectory", "time", r.t, "s", "time");
    for (const auto& [name, v] : r.vars) {
      w.writeSeries("trajectory", name, "time", v.y, v.units, name);
      if (!v.dydt.empty()) w.writeSeries("trajectory", "ddt_" + name, "time", v.dydt, v.units + "/s", "d/dt " + name);
    }
    w.writeSeries("trajectory", "is_event_sample", "time", r.is_event, "1", "event sample");
    w.writeSeries("trajectory", "mode", "time", std::vector<std::int32_t>(r.t.size(), 0), "1", "model mode");
    w.writeSeries("trajectory", "gimbal_flag", "time", std::vector<std::int8_t>(r.t.size(), 0), "1", "gimbal");
    w.setInt8ArrayAttr("/trajectory/gimbal_flag", "flag_values", {0, 1, -1});
    w.setStringAttr("/trajectory/gimbal_flag", "flag_meanings", "free stuck_pos stuck_neg");
  }
  std::vector<std::int64_t> idx(r.event_t.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::int64_t>(i);
  w.writeScale("events", "event", idx, "1", "event index");
  w.writeSeries("events", "t", "event", r.event_t, "s", "event time");
  w.writeSeries("events", "kind", "event", r.event_kind, "1", "event kind");
  std::vector<std::int8_t> codes8(r.codes.begin(), r.codes.end());
  w.setInt8ArrayAttr("/events/kind", "flag_values", codes8);
  w.setStringAttr("/events/kind", "flag_meanings", r.meanings);
  w.commit();
}

class Compare : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "lvsim_cmp_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir = tmpl;
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  CompareResult run(const SynthRun& a, const SynthRun& b, const CompareOptions& opt = {}) {
    write(a, file("a.h5"));
    write(b, file("b.h5"));
    return compareRuns(file("a.h5"), file("b.h5"), opt);
  }
  const VariableError& var(const CompareResult& r, const std::string& name) {
    for (const auto& v : r.variables)
      if (v.name == name) return v;
    throw std::runtime_error("no variable " + name);
  }
  fs::path dir;
};

constexpr double kEps = 1e-6;

// A = cos t + eps t, B = cos t on one grid (no interpolation): e_i = eps t_i, peak = cos 0 = 1.
// Rounding: cos t + eps t is rounded to ~1 ulp of 1 (2.2e-16) before the difference, so each e_i
// carries an absolute error of ~2e-16; 1e-15 allows a few ulps. scd: d(scd) = d(rel) / (rel ln 10)
// = 1e-15 / (1e-5 * 2.3) = 4e-11.
TEST_F(Compare, MetricsMatchClosedFormsForLinearDrift) {
  const double h = 0.01;
  SynthRun a = grid(0, 10, h), b = grid(0, 10, h);
  addVar(a, "theta", [](double t, bool) { return std::cos(t) + kEps * t; });
  addVar(b, "theta", [](double t, bool) { return std::cos(t); }, [](double t, bool) { return -std::sin(t); });
  const CompareResult r = run(a, b);
  ASSERT_EQ(r.variables.size(), 1u);  // ddt_, flags, mode, is_event_sample, time are not variables
  const VariableError& v = r.variables[0];
  const double N = static_cast<double>(a.t.size());  // 1001 samples, t_i = i h
  EXPECT_EQ(r.n_samples, a.t.size());
  EXPECT_EQ(v.name, "theta");
  EXPECT_EQ(v.units, "rad");
  EXPECT_NEAR(v.max_abs, kEps * 10, 1e-15);
  EXPECT_DOUBLE_EQ(v.peak, 1.0);
  EXPECT_NEAR(v.max_rel_peak, kEps * 10, 1e-15);
  EXPECT_NEAR(v.t_max, 10.0, 1e-12);
  EXPECT_NEAR(v.scd, -std::log10(kEps * 10), 1e-10);
  // rms = eps h sqrt(sum_{i<N} i^2 / N) = eps h sqrt((N-1)(2N-1)/6)
  EXPECT_NEAR(v.rms, kEps * h * std::sqrt((N - 1) * (2 * N - 1) / 6), 1e-15);
  EXPECT_DOUBLE_EQ(r.t_start, 0.0);
  EXPECT_NEAR(r.t_end, 10.0, 1e-12);
}

// A = (1 + eps) cos t against B = cos t: e = eps cos t, max at t = 0; reference a divides by the
// peak of A, 1 + eps. Same rounding argument as above.
TEST_F(Compare, ReferenceSelectsWhosePeakNormalises) {
  SynthRun a = grid(0, 3, 0.01), b = grid(0, 3, 0.01);
  addVar(a, "q", [](double t, bool) { return (1 + kEps) * std::cos(t); });
  addVar(b, "q", [](double t, bool) { return std::cos(t); });
  CompareOptions opt;
  const VariableError vb = run(a, b, opt).variables.at(0);
  opt.reference = "a";
  const VariableError va = run(a, b, opt).variables.at(0);
  EXPECT_NEAR(vb.max_rel_peak, kEps, 1e-15);
  EXPECT_NEAR(va.max_rel_peak, kEps / (1 + kEps), 1e-15);
  EXPECT_DOUBLE_EQ(va.peak, 1 + kEps);
  EXPECT_DOUBLE_EQ(vb.t_max, 0.0);
  EXPECT_DOUBLE_EQ(va.max_abs, vb.max_abs);
}

// B on a coarse irregular grid with exact rates; A on a fine grid. Cubic Hermite reproduces a cubic
// exactly, so only rounding remains: terms of size <= |y| ~ 30 summed in 4 products, a few ulps of 30
// = ~1e-14 absolute, i.e. < 1e-14 relative to the peak (~40). Without rates (linear), a parabola t^2
// at the midpoints of a uniform grid h is off by exactly h^2/4.
TEST_F(Compare, HermiteExactForCubicLinearWithoutRates) {
  auto cubic = [](double t, bool) { return 1.5 - 2 * t + 0.7 * t * t + 1.1 * t * t * t; };
  auto dcubic = [](double t, bool) { return -2 + 1.4 * t + 3.3 * t * t; };
  SynthRun a = grid(0, 3, 0.013), b;
  for (double t : {0.0, 0.31, 0.5, 0.97, 1.6, 1.75, 2.4, 3.0}) {
    b.t.push_back(t);
    b.is_event.push_back(0);
  }
  addVar(a, "x", cubic);
  addVar(b, "x", cubic, dcubic);
  const VariableError vx = run(a, b).variables.at(0);
  EXPECT_GT(vx.peak, 30.0);
  EXPECT_LT(vx.max_rel_peak, 1e-14);
  EXPECT_GT(vx.scd, 14.0);

  const double h = 0.1;
  SynthRun am = grid(h / 2, 2 - h / 2, h), bl = grid(0, 2, h);
  addVar(am, "z", [](double t, bool) { return t * t; });
  addVar(bl, "z", [](double t, bool) { return t * t; });  // no ddt_z: linear
  const VariableError vz = run(am, bl).variables.at(0);
  EXPECT_NEAR(vz.max_abs, h * h / 4, 1e-14);  // rounding of t^2 <= 4 and of the midpoints
  EXPECT_NEAR(vz.rms, h * h / 4, 1e-14);
}

// A step of 5 at an event both runs share (event pair at t = 1): the before segment ends at the
// before value and the after segment starts at the after value, so y = t (+ 5 after) is reproduced
// exactly by the Hermite on each side; a spline or any stencil reaching over the jump would err by O(5).
TEST_F(Compare, NoInterpolationAcrossSharedEvent) {
  auto step = [](double t, bool after) { return t + (t > 1 || after ? 5.0 : 0.0); };
  auto rate = [](double, bool) { return 1.0; };
  SynthRun a = grid(0, 2, 0.1, {1.0}), b = grid(0, 2, 0.07, {1.0});
  addVar(a, "y", step);
  addVar(b, "y", step, rate);
  const CompareResult r = run(a, b);
  EXPECT_EQ(r.n_samples, a.t.size() - 2);  // the two event samples of A are not compared
  EXPECT_LT(r.variables.at(0).max_abs, 1e-14);

  // A sample of A at exactly B's event time (A has no event there) sees B's after value.
  SynthRun a2 = grid(0, 2, 0.1);
  addVar(a2, "y", [](double t, bool) { return t + (t >= 1 - 1e-12 ? 5.0 : 0.0); });
  EXPECT_LT(run(a2, b).variables.at(0).max_abs, 1e-14);
}

// Events at different times, off the 0.01 s grid: between t_b = 1.005 and t_a = 1.055 the runs are in
// different phases (error 5, the step); excluding +-0.06 s around both events removes the samples in
// [0.945, 1.115], i.e. 0.95 ... 1.11 = 17 of the 201 grid samples (window edges 0.005 from the grid).
TEST_F(Compare, ExcludeWindowsAroundEvents) {
  SynthRun a = grid(0, 2, 0.01, {1.055}), b = grid(0, 2, 0.01, {1.005});
  auto stepAt = [](double te) {
    return [te](double t, bool after) { return t + (t > te || after ? 5.0 : 0.0); };
  };
  addVar(a, "y", stepAt(1.055));
  addVar(b, "y", stepAt(1.005), [](double, bool) { return 1.0; });
  a.event_t = {1.055};
  a.event_kind = {0};
  b.event_t = {1.005};
  b.event_kind = {0};
  const CompareResult all = run(a, b);
  EXPECT_EQ(all.n_samples, 201u);
  const VariableError v = all.variables.at(0);
  EXPECT_NEAR(v.max_abs, 5.0, 1e-12);  // rounding of t + 5
  EXPECT_GT(v.t_max, 1.005);
  EXPECT_LT(v.t_max, 1.055);
  CompareOptions opt;
  opt.exclude_events = 0.06;
  const CompareResult r = run(a, b, opt);
  EXPECT_LT(r.variables.at(0).max_abs, 1e-12);
  EXPECT_EQ(r.n_samples, 201u - 17u);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].dt, 0.05, 1e-15);
}

// Matching by kind name (B uses other codes for the same names), mutual nearest neighbours: the
// extra stick_pos of B at 3.9 loses to 4.002 for A's 4.0; graze (only in A) and breakpoint (only in
// B) stay unmatched.
TEST_F(Compare, EventsMatchedByKindName) {
  SynthRun a = grid(0, 6, 0.5), b = grid(0, 6, 0.5);
  addVar(a, "x", [](double t, bool) { return t; });
  addVar(b, "x", [](double t, bool) { return t; });
  a.event_t = {1.0, 2.0, 3.0, 4.0};
  a.event_kind = {0, 3, 2, 0};  // stick_pos release graze stick_pos
  b.codes = {10, 11, 12, 13, 14, 15};
  b.event_t = {1.001, 1.998, 3.9, 4.002, 5.0};
  b.event_kind = {10, 13, 10, 10, 15};  // stick_pos release stick_pos stick_pos breakpoint
  const CompareResult r = run(a, b);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].kind, "stick_pos");
  EXPECT_NEAR(r.events[0].dt, -0.001, 1e-15);
  EXPECT_EQ(r.events[1].kind, "release");
  EXPECT_NEAR(r.events[1].dt, 0.002, 1e-15);
  EXPECT_EQ(r.events[2].kind, "stick_pos");
  EXPECT_DOUBLE_EQ(r.events[2].t_b, 4.002);
  ASSERT_EQ(r.unmatched.size(), 3u);
  EXPECT_EQ(r.unmatched[0].kind, "graze");
  EXPECT_EQ(r.unmatched[0].run, 'a');
  EXPECT_DOUBLE_EQ(r.unmatched[1].t, 3.9);
  EXPECT_EQ(r.unmatched[1].run, 'b');
  EXPECT_EQ(r.unmatched[2].kind, "breakpoint");
  std::ostringstream table;
  printCompareTable(table, r);
  EXPECT_NE(table.str().find("unmatched graze in A at t = 3 s"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("release"), std::string::npos) << table.str();
}

TEST_F(Compare, DefaultVariablesAreSharedFloatTrajectories) {
  SynthRun a = grid(0, 1, 0.1), b = grid(0, 1, 0.1);
  for (SynthRun* r : {&a, &b}) {
    addVar(*r, "theta", [](double t, bool) { return t; }, [](double, bool) { return 1.0; });
    addVar(*r, "alpha", [](double t, bool) { return 2 * t; });
    addVar(*r, "gimbal_mode", [](double, bool) { return 0.0; });
  }
  addVar(a, "only_in_a", [](double t, bool) { return t; });
  const CompareResult r = run(a, b);
  ASSERT_EQ(r.variables.size(), 2u);
  EXPECT_EQ(r.variables[0].name, "alpha");
  EXPECT_EQ(r.variables[1].name, "theta");
}

// Each bad input: InputError whose one-line message names the file and the object.
TEST_F(Compare, BadFilesGiveClearErrors) {
  SynthRun good = grid(0, 1, 0.1);
  addVar(good, "x", [](double t, bool) { return t; });
  write(good, file("good.h5"));
  auto expectError = [&](const std::string& path, const CompareOptions& opt, const std::string& part) {
    try {
      compareRuns(file("good.h5"), path, opt);
      ADD_FAILURE() << "no error for " << part;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(part), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  write(good, file("notraj.h5"), false);
  expectError(file("notraj.h5"), {}, "/trajectory: no such group");
  expectError(file("missing.h5"), {}, "cannot read file");

  CompareOptions vars;
  vars.variables = {"x", "nope"};
  expectError(file("good.h5"), vars, "/trajectory/nope: no such dataset");

  SynthRun units = good;
  units.vars["x"].units = "m";
  write(units, file("units.h5"));
  expectError(file("units.h5"), {}, "units 'm' differ from 'rad'");

  SynthRun repeat = good;
  repeat.t[3] = repeat.t[2];
  write(repeat, file("repeat.h5"));
  expectError(file("repeat.h5"), {}, "outside an event pair");

  SynthRun late = grid(5, 6, 0.1);
  addVar(late, "x", [](double t, bool) { return t; });
  write(late, file("late.h5"));
  try {
    compareRuns(file("good.h5"), file("late.h5"));
    ADD_FAILURE() << "no overlap accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not overlap"), std::string::npos) << e.what();
  }

  SynthRun kinds = good;
  kinds.meanings = "stick_pos stick_neg";
  write(kinds, file("kinds.h5"));
  expectError(file("kinds.h5"), {}, "/events/kind: flag_values has 6 entries, flag_meanings 2");
}

// Series of other length than time: written over a second scale, as a mismatched schema would be.
TEST_F(Compare, LengthMismatchIsAnError) {
  SynthRun good = grid(0, 1, 0.1);
  addVar(good, "x", [](double t, bool) { return t; });
  write(good, file("good.h5"));
  {
    H5Writer w(file("short.h5"));
    w.writeScale("trajectory", "time", good.t, "s", "time");
    w.writeSeries("trajectory", "is_event_sample", "time", good.is_event, "1", "event sample");
    w.writeScale("trajectory", "other", std::vector<double>{0, 1}, "s", "other");
    w.writeSeries("trajectory", "x", "other", std::vector<double>{0, 1}, "rad", "x");
    w.writeScale("events", "event", std::vector<std::int64_t>{}, "1", "event index");
    w.writeSeries("events", "t", "event", std::vector<double>{}, "s", "t");
    w.writeSeries("events", "kind", "event", std::vector<std::int32_t>{}, "1", "kind");
    w.setInt8ArrayAttr("/events/kind", "flag_values", {0});
    w.setStringAttr("/events/kind", "flag_meanings", "stick_pos");
    w.commit();
  }
  try {
    compareRuns(file("good.h5"), file("short.h5"), CompareOptions{{"x"}});
    ADD_FAILURE() << "short series accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/trajectory/x: has 2 values, /trajectory/time has 11"), std::string::npos)
        << e.what();
  }
}

TEST_F(Compare, ToleranceDecidesExitCode) {
  SynthRun a = grid(0, 10, 0.01), b = grid(0, 10, 0.01);
  addVar(a, "theta", [](double t, bool) { return std::cos(t) + kEps * t; });
  addVar(b, "theta", [](double t, bool) { return std::cos(t); });
  addVar(a, "same", [](double t, bool) { return t; });
  addVar(b, "same", [](double t, bool) { return t; });
  CompareResult r = run(a, b);  // theta: max_rel_peak = 10 eps; same: 0
  std::ostringstream err;
  EXPECT_EQ(compareExitCode(r, std::nullopt, err), 0);
  EXPECT_EQ(compareExitCode(r, 11 * kEps, err), 0);
  EXPECT_TRUE(err.str().empty());
  EXPECT_EQ(compareExitCode(r, 9 * kEps, err), 1);
  EXPECT_NE(err.str().find("theta: max_rel_peak"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find("same"), std::string::npos) << err.str();
  r.variables[1].max_rel_peak = std::nan("");  // a failed run's NaN never passes
  EXPECT_EQ(compareExitCode(r, 1.0, err), 1);
}

TEST_F(Compare, CommandLineExitCodesAndFiles) {
  SynthRun a = grid(0, 10, 0.01), b = grid(0, 10, 0.01);
  addVar(a, "theta", [](double t, bool) { return std::cos(t) + kEps * t; });
  addVar(b, "theta", [](double t, bool) { return std::cos(t); });
  write(a, file("a.h5"));
  write(b, file("b.h5"));
  auto cli = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"lvsim", "compare"});
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    CLI::App app;
    addCompareCommand(app, static_cast<int>(argv.size()), argv.data());
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::RuntimeError& e) {
      return e.get_exit_code();
    }
    return 0;
  };
  const std::string csv = file("c.csv"), h5 = file("c.h5");
  EXPECT_EQ(cli({file("a.h5"), file("b.h5"), "--tol", "1e-4", "--csv", csv, "--h5", h5}), 0);
  EXPECT_EQ(cli({file("a.h5"), file("b.h5"), "--tol", "1e-6"}), 1);
  EXPECT_EQ(cli({file("a.h5"), file("missing.h5")}), 2);
  EXPECT_EQ(cli({file("a.h5"), file("b.h5"), "--vars", "theta,nope"}), 2);

  // The files hold the same numbers as the result (17 significant digits in the CSV).
  const CompareResult r = compareRuns(file("a.h5"), file("b.h5"));
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "record,name,units,max_abs,max_rel_peak,rms,t_max,scd,peak,t_a,t_b,dt");
  std::istringstream cells(row);
  std::vector<std::string> c;
  for (std::string s; std::getline(cells, s, ',');) c.push_back(s);
  ASSERT_GE(c.size(), 9u);
  EXPECT_EQ(c[0], "variable");
  EXPECT_EQ(c[1], "theta");
  EXPECT_EQ(std::stod(c[3]), r.variables[0].max_abs);
  EXPECT_EQ(std::stod(c[7]), r.variables[0].scd);
  H5Reader rd(h5);
  EXPECT_EQ(rd.stringAttr("/variables/variable", "names"), "theta");
  EXPECT_EQ(rd.readSeries("/variables/rms").at(0), r.variables[0].rms);
  EXPECT_EQ(rd.scaleName("/variables/max_rel_peak", 0), "variable");
  EXPECT_EQ(rd.readSeries("/events/dt").size(), 0u);
}

}  // namespace
