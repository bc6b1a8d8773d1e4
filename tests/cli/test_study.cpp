// The study engine (src/sim/study.*): state groups, grouped metrics with their closed forms,
// tolerance-proportionality slope, grid expansion, and the executor's order, resume and errors;
// the study-file reader's bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "lvsim/io/errors.hpp"
#include "lvsim/study/study.hpp"
#include "lvsim/study/study_file.hpp"
#include "lvsim/study/study_run.hpp"

using namespace lvsim;

namespace {

StudyMethod cvode(CvodeMethod m, double rtol) {
  StudyMethod s;
  s.method = m, s.rtol = rtol;
  return s;
}

// An in-memory store that counts what it was asked.
struct MemoryStore : StudyStore {
  std::map<std::string, StudyRunResult> saved;
  bool load(const StudyMethod& m, StudyRunResult& out) override {
    auto it = saved.find(runKey(m));
    if (it == saved.end()) return false;
    out = it->second;
    return true;
  }
  void save(const StudyMethod& m, const StudyRunResult& r) override { saved[runKey(m)] = r; }
};

StudyRunResult fakeRun(const StudyMethod& m) {
  StudyRunResult r;
  r.stats["steps"] = std::round(-std::log10(m.rtol) * 100);
  r.errors[0].max_rel_peak = m.rtol;
  return r;
}

}  // namespace

TEST(Study, StateGroupsOfTheClosedLoopStates) {
  EXPECT_EQ(stateGroup("phi_dot"), StateGroup::rigid);
  EXPECT_EQ(stateGroup("Y"), StateGroup::rigid);
  EXPECT_EQ(stateGroup("eta_2_dot"), StateGroup::bending);
  EXPECT_EQ(stateGroup("Ys_3"), StateGroup::slosh);
  EXPECT_EQ(stateGroup("F_N.x4"), StateGroup::control);
  EXPECT_EQ(stateGroup("z_I"), StateGroup::control);
  EXPECT_EQ(stateGroup("beta_dot"), StateGroup::actuator);
  EXPECT_EQ(stateGroup("A.x2"), StateGroup::actuator);
  EXPECT_THROW(stateGroup("omega"), std::invalid_argument);
}

TEST(Study, GroupErrorsFollowTheirDefinitions) {
  const std::vector<std::string> names{"phi", "eta_1", "eta_1_dot"};
  StateErrors e;
  e.max_abs = {1e-6, 2e-4, 1e-5};
  e.rms = {1e-7, 1e-4, 3e-6};
  e.peak = {0.1, 0.01, 0.05};
  e.final_abs = {1e-7, 1e-6, 0.0};
  e.final_ref = {0.01, 1e-3, 0.0};
  e.atol_over_rtol = {0.1, 0.01, 0.05};
  const auto g = groupErrors(names, e);
  const GroupErrors& all = g[0];
  EXPECT_DOUBLE_EQ(all.max_rel_peak, 2e-4 / 0.01);                       // eta_1
  EXPECT_DOUBLE_EQ(all.final_rel_peak, 1e-6 / 0.01);                     // eta_1
  EXPECT_NEAR(all.rms_rel, std::sqrt((1e-12 + 1e-4 + 36e-10) / 3), 1e-15);
  EXPECT_NEAR(all.scd, -std::log10(1e-6 / 1e-3), 1e-12);                 // eta_1_dot: 0/0 left out
  EXPECT_NEAR(all.mescd, -std::log10(1e-6 / (0.01 + 1e-3)), 1e-12);
  const GroupErrors& rigid = g[static_cast<std::size_t>(StateGroup::rigid)];
  EXPECT_DOUBLE_EQ(rigid.max_rel_peak, 1e-6 / 0.1);
  EXPECT_TRUE(std::isnan(g[static_cast<std::size_t>(StateGroup::slosh)].max_rel_peak));  // no slosh state
  e.max_abs[0] = NAN;  // a NaN anywhere shows in the groups that hold it
  const auto h = groupErrors(names, e);
  EXPECT_TRUE(std::isnan(h[0].max_rel_peak));
  EXPECT_DOUBLE_EQ(h[static_cast<std::size_t>(StateGroup::bending)].max_rel_peak, 2e-4 / 0.01);
}

TEST(Study, ProportionalitySlopeOfAPowerLaw) {
  // err = 3 rtol^0.8 exactly: the fit returns 0.8; points below resolve are left out.
  std::vector<double> r{1e-3, 1e-5, 1e-7, 1e-9}, e;
  for (double x : r) e.push_back(3 * std::pow(x, 0.8));
  EXPECT_NEAR(proportionalitySlope(r, e, 0), 0.8, 1e-12);
  e.back() = 1e-30;  // a reference-limited point
  EXPECT_NEAR(proportionalitySlope(r, e, 1e-12), 0.8, 1e-12);
  EXPECT_TRUE(std::isnan(proportionalitySlope({1e-3}, {1e-2}, 0)));
}

TEST(Study, GridIsAProductWithoutRepeatsOrInapplicableSettings) {
  AccuracyGrid g;
  CvodeBlock a;
  a.methods = {CvodeMethod::adams, CvodeMethod::bdf};
  a.rtol = {1e-4, 1e-6};
  a.stald = {false, true};  // STALD with Adams is inapplicable: 2 settings left out
  CvodeBlock b;
  b.methods = {CvodeMethod::bdf};
  b.rtol = {1e-6};
  b.jacobian = {JacobianKind::dq};
  b.linear_solver = {LinearSolverKind::dense, LinearSolverKind::klu};  // dq + KLU: left out
  CvodeBlock c = a;  // all repeats of block a
  c.stald = {false};
  g.blocks = {a, b, c};
  g.rkg_coefficients = {RkgCoefficients::Exact};
  g.rkg_dt = {0.01, 0.005};
  std::size_t skipped = 0;
  const std::vector<StudyMethod> runs = expandGrid(g, &skipped);
  EXPECT_EQ(skipped, 2u + 1u + 0u);
  ASSERT_EQ(runs.size(), 6u + 1u + 2u);
  EXPECT_EQ(describe(runs[0]), "cvode-adams rtol=0.0001 atol=scaled jac=analytic ls=dense q=0 stald=0");
  EXPECT_EQ(describe(runs.back()), "rkg-exact rule=held dt=0.005");
  EXPECT_EQ(runKey(runs.back()), "rkg-exact_rule-held_dt-0.005");
}

TEST(Study, ExecutorKeepsOrderResumesAndIsIndependentOfThreads) {
  std::vector<StudyMethod> runs;
  for (int k = 3; k <= 11; ++k) runs.push_back(cvode(k % 2 ? CvodeMethod::bdf : CvodeMethod::adams, std::pow(10.0, -k)));
  MemoryStore s1, s4;
  std::atomic<int> calls{0};
  std::size_t last_done = 0;
  auto run = [&](const StudyMethod& m) { ++calls; return fakeRun(m); };
  const auto r1 = executeStudy(runs, 1, s1, run, {});
  const auto r4 = executeStudy(runs, 4, s4, run,
                               [&](std::size_t done, std::size_t total, double) {
                                 last_done = done;
                                 EXPECT_EQ(total, runs.size());
                               });
  EXPECT_EQ(calls, 2 * static_cast<int>(runs.size()));
  EXPECT_EQ(last_done, runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(r1[i].errors[0].max_rel_peak, runs[i].rtol);
    EXPECT_EQ(r4[i].stats.at("steps"), r1[i].stats.at("steps"));
  }
  // Resume: everything stored, nothing runs again.
  calls = 0;
  const auto again = executeStudy(runs, 2, s4, run, {});
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(again[4].errors[0].max_rel_peak, runs[4].rtol);
}

TEST(Study, ExecutorRethrowsTheFirstErrorAfterJoining) {
  std::vector<StudyMethod> runs;
  for (int k = 3; k <= 8; ++k) runs.push_back(cvode(CvodeMethod::adams, std::pow(10.0, -k)));
  MemoryStore store;
  auto run = [](const StudyMethod& m) -> StudyRunResult {
    if (m.rtol < 1e-5) throw std::runtime_error("boom");
    return fakeRun(m);
  };
  EXPECT_THROW(executeStudy(runs, 2, store, run, {}), std::runtime_error);
  EXPECT_LE(store.saved.size(), 3u);  // only the runs that succeeded were stored
}

namespace {

std::string writeStudyFile(const std::string& name, const std::string& body) {
  const std::string path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << "kind = \"accuracy\"\ncase = \"" LVSIM_SOURCE_DIR "/tests/data/case_small.toml\"\n" << body;
  return path;
}

std::string readError(const std::string& path) {
  try {
    readStudy(path, "accuracy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kReference =
    "[reference]\na = { solver = \"cvode\", method = \"adams\", rtol = 1e-12 }\n"
    "b = { solver = \"cvode\", method = \"bdf\", rtol = 1e-13 }\nresolve = 1e-7\n";

}  // namespace

TEST(StudyFile, ReadsTheShippedStudies) {
  const StudySpec s = readStudy(LVSIM_SOURCE_DIR "/configs/studies/accuracy_small.toml", "accuracy");
  EXPECT_FALSE(expandGrid(s.grid).empty());
  const StudySpec r = readStudy(LVSIM_SOURCE_DIR "/configs/studies/accuracy.toml", "accuracy");
  std::size_t skipped = 0;
  EXPECT_GT(expandGrid(r.grid, &skipped).size(), 50u);
  EXPECT_GT(skipped, 0u);  // dq + KLU
  for (const char* f : {"events.toml", "events_aero.toml", "events_small.toml"})
    EXPECT_FALSE(expandGrid(readStudy(std::string(LVSIM_SOURCE_DIR "/configs/studies/") + f, "events").grid).empty()) << f;
}

TEST(StudyFile, BadInputNamesTheKey) {
  const std::string grid = "[[grid]]\nmethod = [\"adams\"]\nrtol = [1e-6]\n";
  EXPECT_NE(readError(writeStudyFile("s1.toml", std::string(kReference) + grid + "colour = 1\n")).find("colour"),
            std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s2.toml", std::string(kReference) + "[[grid]]\nmethod = [\"adams\"]\nrtol = []\n"))
                .find("grid[1].rtol: empty list"),
            std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s3.toml", std::string(kReference))).find("grid: empty grid"), std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s4.toml", std::string(kReference) + grid + "[rkg]\ndt = [0.003]\n"))
                .find("rkg.dt: step 0.003 s does not divide dt_out"),
            std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s5.toml", std::string(kReference) + "[[grid]]\nmethod = [\"euler\"]\nrtol = [1e-6]\n"))
                .find("grid[1].method: unknown value 'euler'"),
            std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s6.toml", "[reference]\na = { solver = \"cvode\", method = \"adams\", rtol = 1e-12 }\n"
                                                "b = { solver = \"cvode\", method = \"adams\", rtol = 1e-12 }\nresolve = 1e-7\n" +
                                                    grid))
                .find("reference.b: the two solutions must be computed differently"),
            std::string::npos);
  const std::string arkode = "[reference]\na = { solver = \"cvode\", method = \"adams\", rtol = 1e-12 }\n"
                             "b = { solver = \"arkode\", table = \"ARKODE_KNOTH_WOLKE_3_3\", rtol = 1e-12 }\nresolve = 1e-7\n";
  EXPECT_NE(readError(writeStudyFile("s7.toml", arkode + grid)).find("reference.b.table: 'ARKODE_KNOTH_WOLKE_3_3' has no embedding"),
            std::string::npos);
  EXPECT_NE(readError(writeStudyFile("s8.toml", std::string(kReference) + "event_resolve = 1e-11\n" + grid))
                .find("reference.event_resolve: applies to kind events only"),
            std::string::npos);
}

TEST(StudyFile, ArkodeReferenceAndEventResolve) {
  const StudySpec s = readStudy(LVSIM_SOURCE_DIR "/configs/studies/events.toml", "events");
  const StudyMethod& b = s.reference.methods[1];
  EXPECT_EQ(b.solver, SolverKind::Arkode);
  EXPECT_EQ(describe(b), "arkode-ARKODE_VERNER_8_5_6 rtol=1e-14 atol=scaled");
  EXPECT_EQ(s.reference.event_resolve, 1e-11);
  const std::vector<double> peaks(28, 2.0);
  const RunCase c = studyCase(s, b, peaks);
  EXPECT_EQ(c.solver, SolverKind::Arkode);
  EXPECT_EQ(c.arkode.table, "ARKODE_VERNER_8_5_6");
  ASSERT_EQ(c.arkode.atol_vec.size(), 28u);
  EXPECT_EQ(c.arkode.atol_vec[0], 2e-14);  // rtol * peak: the scaled policy
}

// `--breakpoints stop` on a B.4 gain case: g3 and g4 step at TGC8 and TGC9, so the RHS jumps there.
// Keeping CVODE's history across a jump failed (CV_ERR_FAILURE at t = TGC8: every step from the
// breakpoint carries the full jump); the driver now starts a new segment where the RHS jumps and
// keeps the history where it is continuous. The stop run must then agree with the reinit run to
// the tolerance level (both integrate the same pieces; rtol 1e-8 -> 1e-5 of peak is generous).
#include "lvsim/io/run_case.hpp"
#include "lvsim/io/run_setup.hpp"

namespace {

std::string b4Case() {
  std::ifstream in(LVSIM_SOURCE_DIR "/tests/data/case_small.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const auto v = s.find("\"vehicle_small.toml\"");
  s.replace(v, 20, "\"" LVSIM_SOURCE_DIR "/tests/data/vehicle_small.toml\"");
  const auto g0 = s.find("[control.gains]"), g1 = s.find("[wind]");
  s.replace(g0, g1 - g0,
            "[control.gains]\nform = \"B.4\"\na_o = 0.9\na_1 = 0.69\ng_31 = 0.3\ng_32 = 0.1\ng_41 = 0.02\n"
            "g_42 = 0.01\nTGC8 = 3.0\nTGC9 = 6.0\n\n");
  const std::string path = std::filesystem::temp_directory_path() / "lvsim_b4_case.toml";
  std::ofstream(path) << s;
  return path;
}

HybridResult runWith(BreakpointPolicy p, const std::string& file) {
  RunCase c = readRunCase(file);
  c.cvode.breakpoints = p;
  c.cvode.rtol = 1e-8;
  RunSetup s = buildRun(c);
  DriverOptions d = c.driver;
  d.t0 = c.t0, d.t_final = c.t_final;
  return runHybridCvode(*s.model, s.y0, c.cvode, d);
}

}  // namespace

TEST(BreakpointsStop, B4GainStepsPassAndAgreeWithReinit) {
  const std::string file = b4Case();
  const HybridResult stop = runWith(BreakpointPolicy::stop, file);
  ASSERT_EQ(stop.status, RunStatus::ok) << stop.message;
  const HybridResult reinit = runWith(BreakpointPolicy::reinit, file);
  ASSERT_EQ(reinit.status, RunStatus::ok) << reinit.message;
  EXPECT_DOUBLE_EQ(stop.t_end, reinit.t_end);
  // Both stop at every breakpoint; reinit starts a new segment at each, stop only where the RHS
  // jumps (here TGC8 and TGC9 are the only breakpoints; the other segments begin at stop events).
  std::vector<double> starts;
  for (const StatMap& seg : stop.stats.segments) starts.push_back(seg.at("t_start"));
  EXPECT_NE(std::find(starts.begin(), starts.end(), 3.0), starts.end());
  EXPECT_NE(std::find(starts.begin(), starts.end(), 6.0), starts.end());
  EXPECT_LE(stop.stats.segments.size(), reinit.stats.segments.size());
  const Eigen::VectorXd diff = (stop.y_end - reinit.y_end).cwiseAbs();
  const double scale = reinit.y_end.cwiseAbs().maxCoeff();
  EXPECT_LT(diff.maxCoeff(), 1e-5 * scale);
}

// Event matching within kinds, k-th to k-th: hand-computed errors per class; a breakpoint is not a
// state event; a missed event counts in count_diff and leaves the matched errors.
TEST(StudyEvents, ErrorsPerClassAndMissedEvents) {
  const std::vector<TimedEvent> ref{{"stick_pos", 1.0}, {"release", 2.0}, {"breakpoint", 2.5},
                                    {"stick_neg", 3.0}, {"release", 4.0}, {"aero_switch", 5.0}};
  const std::vector<TimedEvent> run{{"stick_pos", 1.001}, {"release", 1.9}, {"stick_neg", 3.02},
                                    {"release", 4.003}, {"aero_switch", 5.0005}};
  const EventErrors e = eventErrors(run, ref);
  EXPECT_NEAR(e.contact, 0.02, 1e-12);
  EXPECT_NEAR(e.release, 0.1, 1e-12);
  EXPECT_NEAR(e.aero, 0.0005, 1e-12);
  EXPECT_NEAR(e.max, 0.1, 1e-12);
  EXPECT_EQ(e.count_diff, 0.0);  // the breakpoint is ignored on both sides
  const std::vector<TimedEvent> missed{{"stick_pos", 1.0}, {"release", 2.0}};
  const EventErrors m = eventErrors(missed, ref);
  EXPECT_EQ(m.count_diff, 3.0);  // stick_neg, release, aero_switch missing
  EXPECT_EQ(m.contact, 0.0);
  EXPECT_TRUE(std::isnan(m.aero));  // no aero switch matched
  const EventErrors none = eventErrors({}, {{"breakpoint", 1.0}});
  EXPECT_TRUE(std::isnan(none.max));
  EXPECT_EQ(none.count_diff, 0.0);
}
