#pragma once
// `lvsim study`: integrator studies on one case (docs/study-format.md). A study is a list of runs,
// each a full integrator setting, compared against a reference computed by two independent methods
// with per-state absolute tolerances scaled to each state's peak (from a first pass). This header is
// the engine: the specification, the grid expansion, the metrics and the parallel, resumable
// executor. The files (study TOML, per-run results, the study HDF5) are read and written in
// study/study_file.*; the runs themselves in study_run.cpp.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lvsim/io/run_case.hpp"  // RunCase (moves to the simulation layer with buildRun)
#include "lvsim/solvers/solver_stats.hpp"

namespace lvsim {

// Error metrics are reported for the whole state and per group of states.
enum class StateGroup { all, rigid, bending, slosh, control, actuator };
constexpr std::size_t kNumStateGroups = 6;
const char* toString(StateGroup g);
// rigid: Y, phi and rates; bending: eta_i; slosh: Ys_j; actuator: beta, beta_dot and A.x*; control:
// every filter and integrator state (F_*, z_I). Throws std::invalid_argument on an unknown name.
StateGroup stateGroup(const std::string& state_name);

// scalar: the case's scalar atol; scaled: atol_i = rtol * peak_i (peak_i from the first pass,
// floored at kPeakFloor), i.e. every state gets the relative tolerance at its own scale.
enum class AtolPolicy { scalar, scaled };
constexpr double kPeakFloor = 1e-30;
const char* toString(AtolPolicy p);

// One integrator setting: CVODE (method, tolerances, Jacobian, linear solver, max order, STALD) or
// RKG (coefficients, step).
struct StudyMethod {
  SolverKind solver = SolverKind::Cvode;
  CvodeMethod method = CvodeMethod::adams;
  double rtol = 1e-8;
  AtolPolicy atol = AtolPolicy::scaled;
  JacobianKind jacobian = JacobianKind::analytic;
  LinearSolverKind linear_solver = LinearSolverKind::dense;
  int max_order = 0;  // 0: CVODE's default
  bool stald = false;
  RkgCoefficients coefficients = RkgCoefficients::Exact;
  StopRule rule = StopRule::held;  // the gimbal-stop rule at step boundaries
  double dt = 0;
  std::string table;  // SolverKind::Arkode (reference solutions only): the ARKODE table; rtol, atol as CVODE
};
// "cvode-adams rtol=1e-08 atol=scaled jac=analytic ls=dense q=0 stald=0",
// "arkode-ARKODE_VERNER_8_5_6 rtol=1e-14 atol=scaled" or "rkg-exact rule=held dt=0.001".
std::string describe(const StudyMethod& m);
// A stable file-name key of the setting (the per-run result file is DIR/runs/<key>.h5).
std::string runKey(const StudyMethod& m);
// Why CVODE or the case reader would reject the setting ("" if it is valid): KLU without the
// analytic Jacobian, STALD with Adams, max order beyond the method's.
std::string inapplicable(const StudyMethod& m);

// The accuracy grid: blocks, each a full product of its axes (an axis a block leaves out has one
// value: scaled atol, analytic Jacobian, dense, default order, no STALD); plus the RKG sweep.
struct CvodeBlock {
  std::vector<CvodeMethod> methods;
  std::vector<double> rtol;
  std::vector<AtolPolicy> atol{AtolPolicy::scaled};
  std::vector<JacobianKind> jacobian{JacobianKind::analytic};
  std::vector<LinearSolverKind> linear_solver{LinearSolverKind::dense};
  std::vector<int> max_order{0};
  std::vector<bool> stald{false};
};
struct AccuracyGrid {
  std::vector<CvodeBlock> blocks;
  std::vector<RkgCoefficients> rkg_coefficients;  // RKG sweep (empty: none)
  std::vector<StopRule> rkg_rules{StopRule::held};
  std::vector<double> rkg_dt;
};

struct StudyReference {
  std::array<StudyMethod, 2> methods;  // two independent solutions
  // The smallest error the study reports: a reference whose two solutions differ by more than
  // resolve / 10 (max relative-to-peak over every state) is refused.
  double resolve = 1e-8;
  // KIND events: the smallest event-time error the study reports [s]; a reference whose two event
  // lists differ by more than event_resolve / 10 (or in their count) is refused. 0: not given.
  double event_resolve = 0;
  double first_pass_rtol = 1e-8;  // the pass whose peaks scale atol (Adams, the case's scalar atol)
};

struct StudySpec {
  std::string file;   // the study file
  // accuracy | events | rkg-order (the same engine; rkg-order has the RKG sweep only) | stiffness
  // (frozen-time eigenvalues and the CVODE runs' h lambda, study/study_stiffness.hpp; no reference)
  std::string kind;
  RunCase base;       // the case, with the study's span and output grid
  double scalar_atol = 1e-10;
  int repeats = 1;    // CPU time: median over this many identical runs
  StudyReference reference;
  AccuracyGrid grid;
  std::vector<double> frozen_times;  // stiffness: the frozen times (increasing, in [t0, t_final])
};

// The grid's runs in a fixed order (blocks in file order, then the RKG sweep), each setting once
// (a setting two blocks share is kept at its first place); inapplicable settings are left out and
// counted in `skipped`.
std::vector<StudyMethod> expandGrid(const AccuracyGrid& g, std::size_t* skipped = nullptr);

// Errors of one run against the reference, for one group of states. Over time (the run's output
// samples, the reference interpolated, lvsim compare's definitions): max_rel_peak = max over the
// group of max|e_i| / peak_i, rms_rel = sqrt(mean over the group of (rms_i / peak_i)^2). At the
// final time T: final_rel_peak = max |e_i(T)| / peak_i; scd = -log10 max |e_i(T)| / |ref_i(T)|
// (Bari IVP test set); mescd = -log10 max |e_i(T)| / (atol_i / rtol + |ref_i(T)|) with the run's
// tolerances (Bari's mixed form; for RKG atol_i / rtol := peak_i).
struct GroupErrors {
  double max_rel_peak = 0, rms_rel = 0, final_rel_peak = 0, scd = 0, mescd = 0;
};

// What a study keeps of one run. Everything but cpu_s is a deterministic function of the setting.
struct StudyRunResult {
  bool ok = true;
  std::string message;  // failure: the one-line message
  double failure_time = 0;
  // steps, rhs_evals (incl. difference-quotient ones: rhs_evals_ls), jac_evals, lin_setups,
  // err_test_fails, nonlin_conv_fails, root_evals, events, segments, and for RKG steps, rhs_evals.
  StatMap stats;
  double cpu_s = 0;  // median thread CPU time over the repeats
  std::array<GroupErrors, kNumStateGroups> errors{};
};

// Event-time errors of a run against the reference's event list (events kind,
// docs/study-format.md "Events"). Events are matched within their kind (stick_pos, stick_neg,
// graze, release, aero_switch; breakpoints are not state events and are ignored), k-th to k-th in
// time order. contact: stick_pos, stick_neg and graze; release; aero: aero_switch; each the max
// |t - t_ref| over the matched events of the class (NaN if no event of the class is matched),
// max over all classes; count_diff: sum over kinds of |n - n_ref| (a missed or extra event: the
// errors then cover the matched ones only).
struct TimedEvent {
  std::string kind;
  double t = 0;
};
struct EventErrors {
  double contact = 0, release = 0, aero = 0, max = 0, count_diff = 0;
};
EventErrors eventErrors(const std::vector<TimedEvent>& run, const std::vector<TimedEvent>& ref);

// Per-state data of the reference: peaks (over the reference trajectory), the state at the final
// time, the tolerances used, and the agreement of the two solutions.
struct ReferenceSummary {
  std::vector<std::string> names;
  std::vector<double> first_pass_peak;  // scales atol
  std::vector<double> peak, final_value;  // of solution A
  std::vector<double> agreement;          // max_rel_peak of B against A, per state
  std::array<double, kNumStateGroups> group_agreement{};
  std::string file_a, file_b;  // run files of the two solutions
  std::vector<TimedEvent> events;  // of solution a
  EventErrors event_agreement;     // solution b's event times against a's
};

// Groups the per-state errors (max_abs_i, rms_i over time, e_i(T)) into GroupErrors.
struct StateErrors {
  std::vector<double> max_abs, rms, final_abs, final_ref, peak, atol_over_rtol;
};
std::array<GroupErrors, kNumStateGroups> groupErrors(const std::vector<std::string>& names, const StateErrors& e);

// Slope of log10(err) vs log10(rtol) by least squares over the points with finite positive error
// at or above `resolve` (NaN with fewer than two): tolerance proportionality.
double proportionalitySlope(const std::vector<double>& rtol, const std::vector<double>& err, double resolve);

// Persisted per-run results (resume): load returns false if the run has not been stored.
class StudyStore {
 public:
  virtual ~StudyStore() = default;
  virtual bool load(const StudyMethod& m, StudyRunResult& out) = 0;
  virtual void save(const StudyMethod& m, const StudyRunResult& r) = 0;  // atomically
};

using StudyRunFn = std::function<StudyRunResult(const StudyMethod&)>;
using StudyProgressFn = std::function<void(std::size_t done, std::size_t total, double elapsed_s)>;

// Runs every setting not already in the store on `jobs` threads, saving each result as it
// completes, and returns the results in the order of `runs`. The first exception of a run (not a solver failure: those are
// results) stops the study and is rethrown after the threads have joined.
std::vector<StudyRunResult> executeStudy(const std::vector<StudyMethod>& runs, int jobs, StudyStore& store,
                                         const StudyRunFn& run, const StudyProgressFn& progress);

// Median of a non-empty list.
double median(std::vector<double> v);

}  // namespace lvsim
