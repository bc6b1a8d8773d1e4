// The whole reference flight (configs/saturn_v_as506_case.toml: t0 = 0.3 s to S-IC OECO at
// 161.63 s, dt_out = 0.01 s, the run recorder observing) per integrator, and the RHS and Jacobian
// of the reference vehicle. The Data Program's tables are computed once per process (setup, not
// timed); each timed iteration is the integration part of `lvsim run`: simulate() on a problem
// built from those tables (the problem is built outside the timing). Run: build/bench_flight, or
// scripts/bench.sh for medians of repeats. Figures and their reading: docs/performance.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "lvsim/io/run_setup.hpp"
#include "lvsim/sim/simulate.hpp"

// Under `valgrind --tool=callgrind --instr-atstart=no` only the timed integrations are
// instrumented (scripts/bench.sh --callgrind); outside valgrind the requests cost nothing.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

using namespace lvsim;

namespace {

RunCase referenceCase() { return readRunCase(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506_case.toml"); }

// The reference vehicle's Data Program, once per process. (To read the tables from a coefficient
// file instead, this is the one line to change.)
const DataProgramResult& referenceTables() {
  static const DataProgramResult data = runCaseDataProgram(referenceCase());
  return data;
}

// atol_i = rtol s_i with s_i = max(peak_i, 1e-6 max_j peak_j) (peak_i: the state's largest |value|
// over the flight, in the state order of `lvsim run --list-states`): the scaled absolute tolerance
// of docs/performance.md, "Benchmarks", where the accuracy of each setting against the rtol 1e-12
// reference is measured.
const std::vector<double> kAtolScale = {
    2.391e-02, 2.070e+03, 2.409e-02, 9.186e-02, 2.347e-02, 1.740e-02, 1.879e-01, 1.584e-01, 1.360e-01, 1.559e-02,
    2.388e+01, 1.304e-02, 2.958e-01, 4.727e-02, 4.260e-02, 2.359e-01, 1.519e-01, 2.831e-01, 2.558e-02, 2.865e-02,
    2.383e-02, 1.505e-02, 1.782e-02, 1.771e+00, 2.384e-02, 1.511e-02, 2.383e-02, 1.504e-02};

RunCase adamsAt(double rtol, BreakpointPolicy breakpoints) {
  RunCase c = referenceCase();
  c.cvode.method = CvodeMethod::adams;
  c.cvode.rtol = rtol;
  c.cvode.atol_vec.clear();
  for (double s : kAtolScale) c.cvode.atol_vec.push_back(rtol * s);
  c.cvode.breakpoints = breakpoints;
  return c;
}

// Adams at rtol 1e-10, reinit at every breakpoint: the setting of the first measurements (a
// decade of margin: 3.0e-7 of peak).
RunCase adams() { return adamsAt(1e-10, BreakpointPolicy::reinit); }

// The cheapest setting that keeps every state within 1e-6 of its peak (docs/performance.md,
// "Benchmarks": 5.9e-7 at rtol 3e-10, 2.9e-6 at 1e-9): Adams, Newton with the analytic dense
// Jacobian (the case's), rtol 3e-10, breakpoints "stop" (CVODE keeps its history across the
// coefficient and wind knots, where the RHS is continuous; a new segment only at the gain switches).
RunCase best() { return adamsAt(3e-10, BreakpointPolicy::stop); }

RunCase bdf() { return referenceCase(); }  // as shipped: BDF, rtol 1e-6, analytic Jacobian

RunCase rkg(RkgCoefficients k) {
  RunCase c = referenceCase();
  c.solver = SolverKind::Rkg;
  c.rkg.dt = 1e-3;
  c.rkg_coefficients = k;
  c.options.accel = accelMethodOf(c);
  return c;
}

RunCase halfFlight() {
  RunCase c = referenceCase();
  c.t_final = c.t0 + 0.5 * (c.t_final - c.t0);
  return c;
}

void flight(benchmark::State& state, const RunCase& c) {
  long steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    RunSetup s = buildRun(c, referenceTables());
    state.ResumeTiming();
    CALLGRIND_START_INSTRUMENTATION;
    const RunOutcome out = simulate(s, c);
    CALLGRIND_STOP_INSTRUMENTATION;
    if (!out.status.ok) {
      state.SkipWithError(out.status.message.c_str());
      break;
    }
    steps = static_cast<long>(out.solution.stats.total.at("steps"));
    benchmark::DoNotOptimize(out.record.t.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_FlightBdf(benchmark::State& s) { flight(s, bdf()); }
void BM_FlightHalfBdf(benchmark::State& s) { flight(s, halfFlight()); }
void BM_FlightAdams(benchmark::State& s) { flight(s, adams()); }
void BM_FlightBest(benchmark::State& s) { flight(s, best()); }
void BM_FlightRkgExact(benchmark::State& s) { flight(s, rkg(RkgCoefficients::Exact)); }
void BM_FlightRkgTables(benchmark::State& s) { flight(s, rkg(RkgCoefficients::Tables)); }

// One model evaluation at a new time each call (the coefficients re-interpolated, as in a step),
// near max q, at the initial state plus a small attitude error.
template <class Eval>
void evaluation(benchmark::State& state, Eval eval) {
  const RunCase c = referenceCase();
  RunSetup s = buildRun(c, referenceTables());
  ClosedLoopVehicle& v = *s.model;
  Eigen::VectorXd y = s.y0;
  y(kPhi) += 1e-3;
  double t = 80;
  for (auto _ : state) eval(v, t += 1e-6, y);
}

void BM_ReferenceRhs(benchmark::State& state) {
  Eigen::VectorXd ydot;
  evaluation(state, [&](ClosedLoopVehicle& v, double t, const Eigen::VectorXd& y) {
    ydot.resize(v.size());
    v.rhs(t, y.data(), ydot.data());
    benchmark::DoNotOptimize(ydot.data());
  });
}

void BM_ReferenceJacobian(benchmark::State& state) {
  Eigen::MatrixXd J;
  evaluation(state, [&](ClosedLoopVehicle& v, double t, const Eigen::VectorXd& y) {
    v.jacobian(t, y.data(), J);
    benchmark::DoNotOptimize(J.data());
  });
}

}  // namespace

BENCHMARK(BM_FlightBdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlightHalfBdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlightAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlightBest)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlightRkgExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlightRkgTables)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceRhs);
BENCHMARK(BM_ReferenceJacobian);
