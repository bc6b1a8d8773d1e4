// The integration loop allocates nothing per step: the RHS, Jacobian, witness (root) and observer
// paths of CVODE (BDF and Adams, dense and KLU), ARKODE (explicit and implicit tables) and RKG
// (LU, cascade exact and cascade tables) on the closed-loop test vehicle. Every heap allocation of
// the process is counted (malloc/calloc/realloc interposed, so SUNDIALS' C allocations, Eigen's
// and operator new are all seen; under ASan the sanitizer's allocator hooks do the counting), and
// the count must not change between two consecutive observer callbacks of one segment after a
// warm-up. Segment starts (CVodeReInit, the segment's statistics map) and events may allocate.
// One exception, inside SUNDIALS 6.4.1: its difference-quotient dense Jacobian (cvLsDenseDQJac,
// arkLsDenseDQJac) wraps each column in a new empty N_Vector, 3 mallocs per Jacobian evaluation;
// the analytic Jacobian (the reference case's) has none, KLU's refactorisation none either.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "lvsim/solvers/arkode_integrator.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/rkg.hpp"
#include "support/closed_loop_vehicle.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LVSIM_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define LVSIM_TEST_ASAN 1
#endif

namespace {
std::atomic<long> g_allocations{0};
void countAllocation() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#ifdef LVSIM_TEST_ASAN
#include <sanitizer/allocator_interface.h>
namespace {
void onMalloc(const volatile void*, size_t) { countAllocation(); }
void onFree(const volatile void*) {}
const bool g_hooked = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree) != 0;
}  // namespace
#else
// glibc's own entry points: the interposed functions count, then forward.
extern "C" {
void* __libc_malloc(size_t n);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t n);
void __libc_free(void* p);
void* malloc(size_t n) noexcept {
  countAllocation();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) noexcept {
  countAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) noexcept {
  countAllocation();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
}
namespace {
const bool g_hooked = true;
}  // namespace
#endif

using namespace lvsim;

namespace {

// Counts the allocations between consecutive callbacks (sample or step) of one segment, from the
// warm_up-th callback on; the interval after an event or a segment change is not counted. Its own
// callbacks allocate nothing.
struct AllocationWatch : Observer {
  long warm_up = 50;
  long callbacks = 0, intervals = 0, allocations = 0, last = 0;
  long jac_evals = 0, jac_evals_counted = 0;  // Jacobian evaluations within the counted intervals
  int segment = 0;
  bool skip_next = true;
  double checksum = 0;  // keeps the samples observed

  // Returns whether the interval that ends here was counted.
  bool tick(int seg) {
    const long now = g_allocations.load(std::memory_order_relaxed);
    if (seg != segment) skip_next = true;
    const bool counted = ++callbacks > warm_up && !skip_next;
    if (counted) {
      ++intervals;
      allocations += now - last;
    }
    skip_next = false;
    segment = seg;
    last = g_allocations.load(std::memory_order_relaxed);
    return counted;
  }
  void sample(double t, const Eigen::VectorXd& y, int, bool is_event) override {
    checksum += t + y(0);
    if (is_event) skip_next = true;
    tick(segment);
  }
  void step(const StepInfo& s) override {
    if (tick(s.segment)) jac_evals_counted += s.jac_evals - jac_evals;
    jac_evals = s.jac_evals;
  }
  void event(const EventRecord&) override { skip_next = true; }
};

// The synthetic loop (tests/support/closed_loop_vehicle.hpp) with its stop witnesses active and a
// small attitude error: it stays off the stop, so the witnesses are evaluated at every step.
struct Loop {
  ClosedLoopVehicle v;
  Eigen::VectorXd y0;
  explicit Loop(AccelMethod accel) : v(makeLoop(accel)), y0(Eigen::VectorXd::Zero(v.size())) { y0(kPhi) = 1e-3; }
  static ClosedLoopVehicle makeLoop(AccelMethod accel) {
    test::Case k;
    k.accel = accel;
    return test::makeVehicle(k);
  }
};

DriverOptions span() {
  DriverOptions d;
  d.t0 = 0;
  d.t_final = 2;  // the table's single node (t = 60 s) is no breakpoint inside: one segment
  d.dt_out = 0.01;
  return d;
}

// per_jacobian: the allocations SUNDIALS makes per Jacobian evaluation (3 for its DQ Jacobian).
void expectNoAllocationPerStep(const AllocationWatch& w, const HybridResult& r, long per_jacobian = 0) {
  ASSERT_TRUE(g_hooked);
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  ASSERT_GT(w.intervals, 100) << "too few steps observed to count";
  if (per_jacobian > 0) {
    ASSERT_GT(w.jac_evals_counted, 0) << "no Jacobian evaluation in the counted steps";
  }
  EXPECT_EQ(w.allocations, per_jacobian * w.jac_evals_counted)
      << "over " << w.intervals << " callback intervals with " << w.jac_evals_counted << " Jacobian evaluations";
}

// SUNDIALS 6.4.1 cvLsDenseDQJac / arkLsDenseDQJac: N_VCloneEmpty (N_VNewEmpty: the vector and its
// ops table, then the serial content) per evaluation.
constexpr long kDqJacobianMallocs = 3;

void cvodeRun(const CvodeOptions& o, long per_jacobian) {
  Loop loop(AccelMethod::LU);
  AllocationWatch w;
  const HybridResult r = runHybridCvode(loop.v, loop.y0, o, span(), &w);
  expectNoAllocationPerStep(w, r, per_jacobian);
  if (o.nonlinear_solver == NonlinearSolverKind::newton)
    EXPECT_GT(r.stats.total.at("jac_evals"), 0);  // the Jacobian path was taken
  else
    EXPECT_GT(r.stats.total.at("nonlin_iters"), 0);  // the fixed-point path was
  EXPECT_GT(r.stats.total.at("root_evals"), 0);  // and the witness path
}

void cvodeCase(CvodeMethod method, LinearSolverKind ls, JacobianKind jac = JacobianKind::analytic) {
  CvodeOptions o;
  o.method = method;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.jacobian = jac;
  o.linear_solver = ls;
  cvodeRun(o, jac == JacobianKind::dq ? kDqJacobianMallocs : 0);
}

// The fixed-point solver, plain and with Anderson acceleration (its QR workspace is allocated at
// creation).
void cvodeFixedPointCase(int m) {
  CvodeOptions o;
  o.method = CvodeMethod::adams;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.nonlinear_solver = NonlinearSolverKind::fixed_point;
  o.fixed_point_m = m;
  cvodeRun(o, 0);
}

TEST(SolverAllocations, CvodeBdfDense) { cvodeCase(CvodeMethod::bdf, LinearSolverKind::dense); }
TEST(SolverAllocations, CvodeAdamsDense) { cvodeCase(CvodeMethod::adams, LinearSolverKind::dense); }
TEST(SolverAllocations, CvodeAdamsFixedPoint) { cvodeFixedPointCase(0); }
TEST(SolverAllocations, CvodeAdamsFixedPointAnderson) { cvodeFixedPointCase(2); }
TEST(SolverAllocations, CvodeBdfKlu) { cvodeCase(CvodeMethod::bdf, LinearSolverKind::klu); }
TEST(SolverAllocations, CvodeBdfDenseDqJacobian) {
  cvodeCase(CvodeMethod::bdf, LinearSolverKind::dense, JacobianKind::dq);
}

// ARKODE's implicit tables use its DQ Jacobian (the wrapper has no analytic one).
void arkodeCase(const std::string& table, long per_jacobian, bool mass_matrix = true) {
  Loop loop(AccelMethod::LU);
  ArkodeOptions o;
  o.table = table;
  o.mass_matrix = mass_matrix;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  AllocationWatch w;
  const HybridResult r = runHybridArkode(loop.v, loop.y0, o, span(), &w);
  expectNoAllocationPerStep(w, r, per_jacobian);
}

TEST(SolverAllocations, ArkodeExplicit) { arkodeCase("ARKODE_DORMAND_PRINCE_7_4_5", 0); }
TEST(SolverAllocations, ArkodeExplicitWithoutMassMatrix) { arkodeCase("ARKODE_VERNER_8_5_6", 0, false); }
TEST(SolverAllocations, ArkodeImplicit) { arkodeCase("ARKODE_SDIRK_5_3_4", kDqJacobianMallocs); }

void rkgCase(AccelMethod accel) {
  Loop loop(accel);
  RkgOptions o;
  o.dt = 1e-3;
  o.t_end = 1;
  o.output_every = 1;  // a sample (a callback) after every step
  AllocationWatch w;
  const HybridResult r = runHybridRkg(loop.v, 0.0, loop.y0, o, &w);
  expectNoAllocationPerStep(w, r);
  EXPECT_GT(r.stats.total.at("witness_evals"), 0);
}

TEST(SolverAllocations, RkgLu) { rkgCase(AccelMethod::LU); }
TEST(SolverAllocations, RkgCascadeExact) { rkgCase(AccelMethod::CascadeExact); }
TEST(SolverAllocations, RkgCascadeTables) { rkgCase(AccelMethod::CascadeTables); }

std::vector<double>* volatile g_keep = nullptr;

// The watch itself sees an allocation made between two callbacks (the test can fail).
TEST(SolverAllocations, WatchSeesAnAllocation) {
  AllocationWatch w;
  w.warm_up = 0;
  const Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  w.sample(0, y, 0, false);
  g_keep = new std::vector<double>(100);  // through a volatile pointer: not elided
  delete g_keep;
  w.sample(1, y, 0, false);
  EXPECT_EQ(w.intervals, 1);
  EXPECT_GE(w.allocations, 1);
}

}  // namespace
