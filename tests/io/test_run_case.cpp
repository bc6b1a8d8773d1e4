// The case-file reader: the shipped cases, attribute round trip, the aero CSV, and the bad-case corpus.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "lvsim/io/case_schema.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/run_case.hpp"
#include "lvsim/sim/case_fields.hpp"

namespace fs = std::filesystem;
using namespace lvsim;

namespace {

const std::string kSrc = LVSIM_SOURCE_DIR;
constexpr double kDeg = M_PI / 180.0;

// A case file in a fresh temporary directory (with extra files), the vehicle given absolutely.
class TempCase {
 public:
  explicit TempCase(const std::string& name) : dir_(fs::temp_directory_path() / ("lvsim_case_" + name)) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempCase() { fs::remove_all(dir_); }
  std::string write(const std::string& file, const std::string& text) const {
    std::ofstream(dir_ / file) << text;
    return (dir_ / file).string();
  }
  std::string caseFile(const std::string& body) const {
    return write("case.toml", "vehicle = \"" + kSrc + "/tests/data/vehicle_small.toml\"\nt_final = 10.0\n" + body);
  }

 private:
  fs::path dir_;
};

const std::string kFilters = R"(
[control.filters]
zeta1 = 0.1
omega1 = { value = 6.8, units = "rad/s" }
zeta2 = 0.7
omega2 = { value = 6.8, units = "rad/s" }
zeta3 = 0.7
omega3 = { value = 4.0, units = "rad/s" }
omega_r1 = { value = 100.0, units = "rad/s" }
omega_r2 = { value = 50.0, units = "rad/s" }
omega_a = { value = 50.0, units = "rad/s" }
)";

std::string readMessage(const std::string& file) {
  try {
    readRunCase(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RunCase, SaturnReferenceCase) {
  const RunCase c = readRunCase(kSrc + "/configs/saturn_v_as506_case.toml");
  EXPECT_EQ(fs::path(c.vehicle), fs::path(kSrc) / "configs" / "saturn_v_as506.toml");
  EXPECT_EQ(c.variant, Variant::Resolved);
  EXPECT_EQ(c.t0, 0.3);
  EXPECT_EQ(c.t_final, 161.63);
  EXPECT_EQ(c.control.option, ControlOption::One);
  EXPECT_EQ(c.control.notch, NotchOption::A);
  EXPECT_DOUBLE_EQ(c.control.filters.omega3, 4.0);
  // AS-506 steps: exact values (piecewise constant, no arithmetic), switches right-continuous.
  const GainSchedule& g = c.control.gains;
  EXPECT_EQ(g.evaluate(105.62).a0, 0.90);
  EXPECT_EQ(g.evaluate(105.62).a1, 0.69);
  EXPECT_EQ(g.evaluate(105.63).a0, 0.45);
  EXPECT_EQ(g.evaluate(105.63).a1, 0.44);
  EXPECT_EQ(g.evaluate(130.63).a0, 0.32);
  EXPECT_EQ(g.evaluate(161.0).a1, 0.30);
  EXPECT_EQ(g.evaluate(50).K_N, 1.0);
  EXPECT_EQ(g.evaluate(50).g2, 0.0);
  EXPECT_EQ(g.breakpoints(), (std::vector<double>{105.63, 130.63}));
  EXPECT_DOUBLE_EQ(c.stop.beta_max, 5.15 * kDeg);
  EXPECT_EQ(c.stop.impact, ImpactLaw::Seed);
  EXPECT_EQ(c.stop.rule, StopRule::held);
  EXPECT_EQ(c.wind.kind, "synthetic");
  EXPECT_EQ(c.wind.trigger, WindTrigger::MaxQ);
  EXPECT_TRUE(fs::exists(c.wind.profile_file));
  EXPECT_EQ(c.solver, SolverKind::Cvode);
  EXPECT_EQ(c.cvode.method, CvodeMethod::bdf);
  EXPECT_EQ(c.cvode.rtol, 1e-6);
  EXPECT_EQ(c.cvode.jacobian, JacobianKind::analytic);
  EXPECT_EQ(c.options.accel, AccelMethod::LU);
  EXPECT_EQ(c.driver.dt_out, 0.01);
  EXPECT_EQ(c.driver.t0, 0.3);
  EXPECT_EQ(c.driver.t_final, 161.63);
}

TEST(RunCase, SmallCase) {
  const RunCase c = readRunCase(kSrc + "/tests/data/case_small.toml");
  EXPECT_TRUE(fs::exists(c.vehicle));
  EXPECT_EQ(c.t_final, 10.0);
  EXPECT_EQ(c.wind.kind, "none");
  EXPECT_DOUBLE_EQ(c.control.filters.omega_a, 8.0 * 2 * M_PI);  // Hz -> rad/s
  EXPECT_EQ(c.initial.values.at("phi"), 0.001);
  EXPECT_EQ(c.control.gains.evaluate(5.0).a0, 0.45);
  // Defaults of the tables the file leaves out.
  EXPECT_TRUE(c.stop.enabled);
  EXPECT_DOUBLE_EQ(c.stop.beta_max, 5.15 * kDeg);
  EXPECT_FALSE(c.aero.nonlinear);
  EXPECT_DOUBLE_EQ(c.aero.alpha_up, 2.0 * kDeg);
  EXPECT_EQ(c.cvode.max_steps, 500);
  EXPECT_EQ(c.cvode.breakpoints, BreakpointPolicy::reinit);
}

// The text of every attribute parses back to the exact double (15 digits when they round-trip, else 17).
TEST(RunCase, AttributesRoundTrip) {
  RunCase c = readRunCase(kSrc + "/configs/saturn_v_as506_case.toml");
  c.t0 = 0.1 + 0.2;  // 0.30000000000000004: needs 17 significant digits
  const auto a = runCaseAttributes(c);
  EXPECT_EQ(std::stod(a.at("t0")), c.t0);
  EXPECT_EQ(std::stod(a.at("t_final")), 161.63);
  EXPECT_EQ(std::stod(a.at("stop.beta_max")), c.stop.beta_max);
  EXPECT_EQ(std::stod(a.at("control.filters.omega1")), 6.8);
  EXPECT_EQ(a.at("control.filters.zeta5"), "nan");  // not given
  EXPECT_EQ(std::stod(a.at("control.gains.a_o1")), 0.45);
  EXPECT_EQ(std::stod(a.at("control.gains.TGC2")), 130.63);
  EXPECT_EQ(a.at("control.gains.TGC3"), "inf");
  EXPECT_EQ(std::stod(a.at("solver.rtol")), 1e-6);
  EXPECT_EQ(std::stod(a.at("solver.atol")), c.cvode.atol);
  EXPECT_EQ(std::stod(a.at("output.dt_out")), 0.01);
  EXPECT_EQ(a.at("variant"), "resolved");
  EXPECT_EQ(a.at("control.notch"), "A");
  EXPECT_EQ(a.at("stop.impact"), "seed");
  EXPECT_EQ(a.at("wind.kind"), "synthetic");
  EXPECT_EQ(a.at("wind.trigger"), "max_q");
  EXPECT_EQ(a.at("solver.kind"), "cvode");
  EXPECT_EQ(a.at("solver.jacobian"), "analytic");
  EXPECT_EQ(a.at("solver.breakpoints"), "reinit");
  EXPECT_EQ(a.at("vehicle"), c.vehicle);
  for (const auto& [k, v] : a) EXPECT_FALSE(v.empty() && k != "aero.table" && k != "coefficient_file") << k;
}

// /config names only the options the chosen nonlinear solver uses: a fixed-point run has no
// linear solver and no Jacobian (the Newton case above records both).
TEST(RunCase, FixedPointConfigHasNoNewtonKeys) {
  TempCase tc("fixed_point");
  const std::string f = tc.caseFile("[control]\noption = 1\n" + kFilters +
                                    "[control.gains]\nform = \"steps\"\na0 = [0.9]\na1 = [0.69]\n"
                                    "[solver]\nmethod = \"adams\"\nnonlinear_solver = \"fixed_point\"\n"
                                    "fixed_point_m = 2\n");
  const auto a = runCaseAttributes(readRunCase(f));
  EXPECT_EQ(a.at("solver.nonlinear_solver"), "fixed_point");
  EXPECT_EQ(a.at("solver.fixed_point_m"), "2");
  EXPECT_EQ(a.count("solver.jacobian"), 0u);
  EXPECT_EQ(a.count("solver.linear_solver"), 0u);
}

TEST(RunCase, RkgCaseAndB4Gains) {
  TempCase tc("rkg");
  const std::string f = tc.caseFile(R"(
[control]
option = 1
use_integral = true
)" + kFilters + R"(
[control.gains]
form = "B.4"
a_o = 0.9
a_o1 = 1.2
m_1 = 0.01
a_2 = 0.05
TGC1 = 20.0
TGC2 = 40.0
[solver]
kind = "rkg"
dt = 0.002
rule = "1967-clamp"
coefficients = "tables"
[output]
dt_out = 0.01
[initial]
beta = 0.01
F_N_1 = 0.0
)");
  const RunCase c = readRunCase(f);
  EXPECT_EQ(c.solver, SolverKind::Rkg);
  EXPECT_EQ(c.rkg.dt, 0.002);
  EXPECT_EQ(c.rkg.rule, StopRule::clamp1967);
  EXPECT_EQ(c.stop.rule, StopRule::clamp1967);  // follows the solver rule when not given
  EXPECT_EQ(c.options.accel, AccelMethod::CascadeTables);
  EXPECT_EQ(c.rkg.output_dt, 0.01);
  EXPECT_EQ(c.rkg.t_end, 10.0);
  EXPECT_TRUE(c.control.use_integral);
  // a_o1 - m_1 t on [TGC1, TGC2): 1.2 - 0.01 * 30 = 0.9 (one rounding: 1e-15 relative).
  EXPECT_NEAR(c.control.gains.evaluate(30.0).a0, 0.9, 1e-15);
  EXPECT_EQ(c.control.gains.evaluate(30.0).a2, 0.05);
  EXPECT_EQ(c.initial.values.size(), 2u);  // names are checked by the run command, not here
}

TEST(RunCase, AeroTableCsv) {
  TempCase tc("aero");
  // C_N = 0.1 t + alpha_deg, x_cp = 50 - alpha_deg on t = {0, 10}, alpha = {0, 2, 4} deg.
  tc.write("aero.csv", "# test table\nt,alpha_deg,C_N,x_cp\n0,0,0,50\n0,2,2,48\n0,4,4,46\n"
                       "10,0,1,50\n10,2,3,48\n10,4,5,46\n");
  const std::string f = tc.caseFile("[control]\noption = 1\n" + kFilters +
                                    "[control.gains]\nform = \"steps\"\na0 = [0.9]\na1 = [0.69]\n"
                                    "[aero]\nnonlinear = true\ntable = \"aero.csv\"\n");
  const RunCase c = readRunCase(f);
  ASSERT_TRUE(c.aero.nonlinear && c.aero.table);
  // Bilinear in (t, alpha) reproduces the affine table exactly up to rounding (1e-12).
  const NonlinearAero a = c.aero.table(5.0, 3.0 * kDeg);
  EXPECT_NEAR(a.C_N, 0.5 + 3.0, 1e-12);
  EXPECT_NEAR(a.x_cp, 47.0, 1e-12);
  EXPECT_NEAR(a.dC_N, 1.0 / kDeg, 1e-9);  // per rad
  const NonlinearAero m = c.aero.table(5.0, -3.0 * kDeg);  // mirrored: C_N odd, x_cp even
  EXPECT_NEAR(m.C_N, -3.5, 1e-12);
  EXPECT_NEAR(m.x_cp, 47.0, 1e-12);

  tc.write("aero.csv", "t,alpha_deg,C_N,x_cp\n0,0,0,50\n0,2,2,48\n10,0,1,50\n10,3,3,48\n");
  const std::string msg = readMessage(f);
  EXPECT_NE(msg.find("aero.table"), std::string::npos) << msg;
  EXPECT_NE(msg.find("data row 4"), std::string::npos) << msg;
}

// Every file of the corpus throws an InputError naming the file and containing its "# expect:" text.
TEST(RunCase, BadCaseCorpus) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kSrc + "/tests/bad_cases")) {
    if (entry.path().extension() != ".toml") continue;
    ++n;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    ASSERT_EQ(first.compare(0, tag.size(), tag), 0) << entry.path();
    const std::string expect = first.substr(tag.size());
    const std::string msg = readMessage(entry.path().string());
    SCOPED_TRACE(entry.path().filename().string() + ": " + msg);
    ASSERT_FALSE(msg.empty()) << "no InputError";
    EXPECT_NE(msg.find(entry.path().filename().string()), std::string::npos);
    EXPECT_NE(msg.find(expect), std::string::npos) << "expected: " << expect;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line";
  }
  EXPECT_GE(n, 15);
}

// docs/case-format.md documents every key of the field lists (sim/case_fields.hpp) in its section:
// a key added to a list and not to the docs fails here.
TEST(RunCase, DocsNameEveryFieldListKey) {
  std::ifstream in(kSrc + "/docs/case-format.md");
  std::map<std::string, std::string> section;  // "## ..." heading -> its text
  std::string line, heading;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) heading = line;
    section[heading] += line + "\n";
  }
  auto text = [&](const std::string& title) {
    for (const auto& [h, t] : section)
      if (h.find(title) != std::string::npos) return t;
    ADD_FAILURE() << "no section " << title;
    return std::string();
  };
  SimCase c;
  KeyCollector top, solver, stop, aero, output;
  visitTopFields(top, c);
  for (SolverKind k : {SolverKind::Cvode, SolverKind::Arkode, SolverKind::Rkg}) visitIntegratorFields(solver, c, k);
  visitSolverCommonFields(solver, c);
  visitStopFields(stop, c.stop);
  visitAeroFields(aero, c.aero);
  visitOutputFields(output, c);
  for (const auto& [table, keys] : {std::pair{"Top level", top.keys}, {"`[solver]`", solver.keys},
                                    {"`[stop]`", stop.keys}, {"`[aero]`", aero.keys}, {"`[output]`", output.keys}}) {
    const std::string t = text(table);
    EXPECT_GE(keys.size(), 2u) << table;
    for (const std::string& k : keys) EXPECT_NE(t.find("`" + k + "`"), std::string::npos) << table << "." << k;
  }
}

// docs/case-format.md holds every table the field lists generate (caseKeyTables, `lvsim case-keys`)
// exactly, between its marker lines, and no block of a table that does not exist: a key added to a
// list and not to the docs, or a doc edited by hand, fails here (scripts/update_case_docs.py fixes it).
TEST(RunCase, DocsTablesAreGenerated) {
  std::ifstream in(kSrc + "/docs/case-format.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string fix = " (run /usr/bin/python3 scripts/update_case_docs.py)";
  std::size_t blocks = 0;
  for (std::size_t at = 0; (at = doc.find("\n<!-- case-keys ", at)) != std::string::npos; ++at) ++blocks;
  const std::vector<KeyTable> tables = caseKeyTables();
  EXPECT_EQ(blocks, tables.size()) << "a marker block names no table" << fix;
  for (const KeyTable& t : tables) {
    const std::string begin = keyTableBegin(t.id) + "\n";
    const std::size_t b = doc.find(begin);
    ASSERT_NE(b, std::string::npos) << t.id << ": no block in docs/case-format.md" << fix;
    const std::size_t e = doc.find(kKeyTableEnd, b);
    ASSERT_NE(e, std::string::npos) << t.id;
    EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), t.markdown) << t.id << fix;
  }
}

// /config names every key of every field list under its section (the writer and the reader run the
// same lists), with the case file's values.
TEST(RunCase, ConfigRecordsEveryListedKey) {
  const RunCase c = readRunCase(kSrc + "/tests/data/case_small.toml");
  const std::map<std::string, std::string> a = runCaseAttributes(c);
  KeyCollector top, control, filters, b4, stop, aero, wind, solver, output;
  visitCaseTopFields(top, c);
  visitControlFields(control, c.control);
  visitFilterFields(filters, c.control.filters);
  visitB4Fields(b4, c.control.gains.params());
  visitStopFields(stop, c.stop);
  visitAeroSection(aero, c);
  visitWindFields(wind, c.wind);
  visitSolverKindField(solver, c);
  visitSolverCommonFields(solver, c);
  visitIntegratorFields(solver, c, c.solver);
  visitOutputFields(output, c);
  for (const auto& [prefix, keys] :
       {std::pair{"", top.keys}, {"control.", control.keys}, {"control.filters.", filters.keys},
        {"control.gains.", b4.keys}, {"stop.", stop.keys}, {"aero.", aero.keys}, {"wind.", wind.keys},
        {"solver.", solver.keys}, {"output.", output.keys}})
    for (const std::string& k : keys) EXPECT_EQ(a.count(prefix + k), 1u) << prefix << k;
  EXPECT_EQ(a.at("control.option"), "1");
  EXPECT_EQ(a.at("control.gains.a_o"), "0.9");  // steps a0[0], mapped by stepSchedule
  EXPECT_NEAR(std::stod(a.at("control.filters.omega_a")), 8.0 * 2 * M_PI, 1e-12);  // 8 Hz in rad/s
  EXPECT_EQ(a.at("wind.kind"), "none");
  EXPECT_EQ(a.at("wind.h_ref_km"), "nan");
  EXPECT_EQ(a.at("solver.rtol"), "1e-06");
}

// [wind] through its field list: h_ref_km in km is held in m; sign is 1 or -1; unknown names are
// named with the model's noun.
TEST(RunCase, WindFieldList) {
  TempCase tc("wind_fields");
  tc.write("w.csv", "altitude[m],speed[m/s],direction[deg]\n0,0,0\n1000,10,90\n");
  const std::string base = "[control]\noption = 1\n[control.gains]\nform = \"steps\"\na0 = [1.0]\na1 = [0.5]\n" + kFilters;
  const RunCase c = readRunCase(
      tc.caseFile(base + "[wind]\nkind = \"measured\"\nprofile = \"w.csv\"\nazimuth_deg = 72.0\nh_ref_km = 11.5\nsign = -1\n"));
  EXPECT_EQ(c.wind.kind, "measured");
  EXPECT_DOUBLE_EQ(c.wind.h_ref, 11500.0);
  EXPECT_EQ(c.wind.sign, -1.0);
  EXPECT_EQ(runCaseAttributes(c).at("wind.h_ref_km"), "11.5");
  const std::string bad = readMessage(tc.caseFile(base + "[wind]\nkind = \"measured\"\nprofile = \"w.csv\"\nazimuth_deg = 72.0\nsign = 2\n"));
  EXPECT_NE(bad.find("wind.sign: must be 1 or -1"), std::string::npos) << bad;
  const std::string plane = readMessage(tc.caseFile(base + "[wind]\nkind = \"measured\"\nprofile = \"w.csv\"\nplane = \"roll\"\n"));
  EXPECT_NE(plane.find("wind.plane: unknown wind plane 'roll' (pitch, yaw)"), std::string::npos) << plane;
}

// --solver (overrideSolverKind): the case file's own integrator options, unused by another
// integrator, are named in one warning line; the same integrator, or a case without such keys, has
// none; an unknown name is an error naming the option.
TEST(RunCase, SolverOverrideNamesUnusedOptions) {
  RunCase c = readRunCase(kSrc + "/tests/data/case_small.toml");
  EXPECT_EQ(c.integrator_keys, (std::vector<std::string>{"atol", "rtol"}));
  RunCase same = c;
  EXPECT_TRUE(overrideSolverKind(same, "cvode", "--solver").empty());
  const std::vector<std::string> w = overrideSolverKind(c, "rkg", "--solver");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(c.solver, SolverKind::Rkg);
  EXPECT_NE(w[0].find("case_small.toml: solver.atol, solver.rtol: cvode options, not used by --solver rkg"), std::string::npos)
      << w[0];
  try {
    overrideSolverKind(c, "lsoda", "--solver");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--solver: unknown integrator 'lsoda' (cvode, arkode, rkg)");
  }
}

// --solver away from RKG on a 1967-clamp case is an error: the clamp acts in RKG's post-step hook
// only, so another integrator would run without the stop.
TEST(RunCase, SolverOverrideRefusesClampOffRkg) {
  TempCase tc("clamp_override");
  RunCase c = readRunCase(tc.caseFile("[control]\noption = 1\n[control.gains]\nform = \"steps\"\na0 = [1.0]\na1 = [0.5]\n" +
                                      kFilters + "[solver]\nkind = \"rkg\"\ndt = 0.001\nrule = \"1967-clamp\"\n"));
  EXPECT_TRUE(overrideSolverKind(c, "rkg", "--solver").empty());
  try {
    overrideSolverKind(c, "cvode", "--solver");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--solver: cvode, but the case's solver.rule = \"1967-clamp\" is an RKG study mode");
  }
}
