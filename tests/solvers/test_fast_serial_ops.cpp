// The -O3 copies (baseline and AVX2) of SUNDIALS' serial vector, dense matrix and dense LU kernels
// (solvers/fast_serial_ops.hpp) against the library's own (a freshly created plain serial vector,
// dense matrix and SUNLinSol_Dense): bit for bit on random data, every special-case branch, and on
// whole CVODE and ARKODE integrations.
#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "lvsim/solvers/fast_serial_ops.hpp"

using namespace lvsim;

namespace {

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameBits(const double* a, const double* b, long n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

// Values of every sign and scale, exact zeros and ones, and the constraint codes -2..2 (so the
// masks, the zero tests and the special cases of the linear sums all take both branches).
double draw(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (kind(rng)) {
    case 0: return 0.0;
    case 1: return 1.0;
    case 2: return static_cast<double>(std::uniform_int_distribution<int>(-2, 2)(rng));
    case 3: return u(rng) * 1e-8;
    case 4: return u(rng) * 1e6;
    default: return u(rng);
  }
}

// The library's ops (no value) or lvsim's copies compiled for one instruction set.
using Ops = std::optional<KernelIsa>;
const Ops kLibrary = std::nullopt;

// Every instruction set of the copies that this CPU runs: each is compared with the library.
std::vector<KernelIsa> testedIsas() {
  std::vector<KernelIsa> isas{KernelIsa::baseline};
  if (kernelIsaAvailable(KernelIsa::avx2)) isas.push_back(KernelIsa::avx2);
  return isas;
}

const char* isaName(KernelIsa isa) { return isa == KernelIsa::avx2 ? "AVX2 copy" : "baseline copy"; }

// Five vectors of length n, either plain serial (the library's ops) or with the fast ops.
struct VectorSet {
  std::vector<N_Vector> v;
  VectorSet(Ops fast, long n, unsigned seed, SUNContext ctx) {
    std::mt19937_64 rng(seed);
    N_Vector tmpl = N_VNew_Serial(n, ctx);
    if (fast) useFastSerialOps(tmpl, *fast);
    v.push_back(tmpl);
    for (int k = 1; k < 5; ++k) v.push_back(N_VClone(tmpl));  // the clones carry the ops
    for (N_Vector x : v)
      for (long i = 0; i < n; ++i) NV_Ith_S(x, i) = draw(rng);
  }
  ~VectorSet() {
    for (N_Vector x : v) N_VDestroy(x);
  }
};

using VectorOp = std::function<double(std::vector<N_Vector>&)>;

// Runs `op` on a plain and on a fast set filled alike; the result and every vector must agree
// bit for bit, for every instruction set, several lengths (the vectorised loops' remainders: 2
// and 4 doubles per instruction) and seeds.
void expectSame(const char* what, const VectorOp& op) {
  Context c;
  for (KernelIsa isa : testedIsas()) {
    SCOPED_TRACE(isaName(isa));
    for (long n : {1L, 2L, 3L, 5L, 7L, 28L, 101L}) {
      for (unsigned seed = 1; seed <= 20; ++seed) {
        VectorSet plain(kLibrary, n, seed, c.ctx), fast(isa, n, seed, c.ctx);
        const double r0 = op(plain.v), r1 = op(fast.v);
        ASSERT_TRUE(sameBits(r0, r1)) << what << " n=" << n << " seed=" << seed << ": " << r0
                                      << " vs " << r1;
        for (size_t k = 0; k < plain.v.size(); ++k) {
          ASSERT_TRUE(sameBits(NV_DATA_S(plain.v[k]), NV_DATA_S(fast.v[k]), n))
              << what << " n=" << n << " seed=" << seed << " vector " << k;
        }
      }
    }
  }
}

TEST(FastSerialOps, ClonesCarryTheFastOpsAndPlainVectorsKeepTheLibrarys) {
  Context c;
  VectorSet plain(kLibrary, 4, 1, c.ctx), fast(KernelIsa::best, 4, 1, c.ctx);
  EXPECT_NE(plain.v[0]->ops->nvlinearsum, fast.v[0]->ops->nvlinearsum);
  EXPECT_EQ(fast.v[4]->ops->nvlinearsum, fast.v[0]->ops->nvlinearsum);
  EXPECT_EQ(fast.v[4]->ops->nvwrmsnorm, fast.v[0]->ops->nvwrmsnorm);
  EXPECT_EQ(plain.v[0]->ops->nvlinearsum, N_VLinearSum_Serial);
  EXPECT_EQ(fast.v[0]->ops->nvlinearcombination, nullptr);  // fused ops stay off, as 6.4.1
  N_Vector empty = N_VCloneEmpty(fast.v[0]);
  EXPECT_EQ(empty->ops->nvscale, fast.v[0]->ops->nvscale);
  N_VDestroy(empty);
}

TEST(FastSerialOps, RefusesOtherImplementations) {
  Context c;
  N_Vector other = N_VNewEmpty(c.ctx);  // an empty vector of a user implementation
  other->ops->nvgetvectorid = [](N_Vector) { return SUNDIALS_NVEC_CUSTOM; };
  EXPECT_THROW(useFastSerialOps(other), std::invalid_argument);
  SUNMatrix S = SUNSparseMatrix(3, 3, 3, CSC_MAT, c.ctx);
  EXPECT_THROW(useFastDenseOps(S, nullptr), std::invalid_argument);
  SUNMatDestroy(S);
  N_VFreeEmpty(other);
}

TEST(FastSerialOps, LinearSumEveryBranchAndAlias) {
  const double a = 0.37, b = -2.9;
  const std::vector<std::pair<double, double>> coeffs = {
      {1, 1}, {1, -1}, {-1, 1}, {1, b}, {a, 1}, {-1, b}, {a, -1}, {a, a}, {a, -a}, {a, b},
      {0, b}, {a, 0}, {0, 0}, {-1, -1}, {1, 0}};
  for (const auto& c : coeffs) {
    const double ca = c.first, cb = c.second;  // not a structured binding: C++17 lambdas cannot capture one
    for (int alias = 0; alias < 3; ++alias) {  // z distinct, z == x, z == y
      expectSame("linearsum", [=](std::vector<N_Vector>& v) {
        N_Vector z = alias == 0 ? v[2] : alias == 1 ? v[0] : v[1];
        N_VLinearSum(ca, v[0], cb, v[1], z);
        return 0.0;
      });
    }
  }
}

TEST(FastSerialOps, ElementWiseOperations) {
  for (double cs : {1.0, -1.0, 0.0, 3.25}) {
    expectSame("scale", [=](auto& v) { N_VScale(cs, v[0], v[1]); return 0.0; });
    expectSame("scale in place", [=](auto& v) { N_VScale(cs, v[0], v[0]); return 0.0; });
  }
  expectSame("const", [](auto& v) { N_VConst(-0.5, v[0]); return 0.0; });
  expectSame("prod", [](auto& v) { N_VProd(v[0], v[1], v[2]); return 0.0; });
  expectSame("div", [](auto& v) { N_VDiv(v[0], v[1], v[2]); return 0.0; });
  expectSame("abs", [](auto& v) { N_VAbs(v[0], v[1]); return 0.0; });
  expectSame("inv", [](auto& v) { N_VInv(v[0], v[1]); return 0.0; });
  expectSame("addconst", [](auto& v) { N_VAddConst(v[0], 0.125, v[1]); return 0.0; });
  expectSame("compare", [](auto& v) { N_VCompare(0.5, v[0], v[1]); return 0.0; });
  expectSame("invtest", [](auto& v) { return double(N_VInvTest(v[0], v[1])); });
  expectSame("constrmask", [](auto& v) { return double(N_VConstrMask(v[0], v[1], v[2])); });
}

TEST(FastSerialOps, Reductions) {
  expectSame("dotprod", [](auto& v) { return N_VDotProd(v[0], v[1]); });
  expectSame("maxnorm", [](auto& v) { return N_VMaxNorm(v[0]); });
  expectSame("wrmsnorm", [](auto& v) { return N_VWrmsNorm(v[0], v[1]); });
  expectSame("wrmsnormmask", [](auto& v) { return N_VWrmsNormMask(v[0], v[1], v[2]); });
  expectSame("min", [](auto& v) { return N_VMin(v[0]); });
  expectSame("wl2norm", [](auto& v) { return N_VWL2Norm(v[0], v[1]); });
  expectSame("l1norm", [](auto& v) { return N_VL1Norm(v[0]); });
  expectSame("minquotient", [](auto& v) { return N_VMinQuotient(v[0], v[1]); });
  expectSame("wsqrsumlocal", [](auto& v) { return N_VWSqrSumLocal(v[0], v[1]); });
  expectSame("wsqrsummasklocal", [](auto& v) { return N_VWSqrSumMaskLocal(v[0], v[1], v[2]); });
}

TEST(FastSerialOps, FusedFallbacksThroughTheReplacedOps) {
  expectSame("linearcombination", [](auto& v) {
    double c[4] = {0.5, -1.0, 1.0, 2.75};
    N_Vector X[4] = {v[0], v[1], v[2], v[3]};
    return double(N_VLinearCombination(4, c, X, v[4]));
  });
  expectSame("scaleaddmulti", [](auto& v) {
    double a[2] = {-0.3, 1.0};
    N_Vector Y[2] = {v[1], v[2]}, Z[2] = {v[3], v[4]};
    return double(N_VScaleAddMulti(2, a, v[0], Y, Z));
  });
}

// ---- dense matrix and LU

struct DenseSet {
  SUNMatrix A, B;
  N_Vector x, y;
  SUNLinearSolver LS;
  DenseSet(Ops fast, long n, unsigned seed, SUNContext ctx, bool singular) {
    std::mt19937_64 rng(seed);
    A = SUNDenseMatrix(n, n, ctx);
    x = N_VNew_Serial(n, ctx);
    y = N_VNew_Serial(n, ctx);
    LS = SUNLinSol_Dense(x, A, ctx);
    auto* content = static_cast<SUNLinearSolverContent_Dense>(LS->content);
    std::fill(content->pivots, content->pivots + n, 0);  // malloc'd; compared after each op
    if (fast) {
      useFastSerialOps(x, *fast);
      useFastSerialOps(y, *fast);
      useFastDenseOps(A, LS, *fast);
    }
    B = SUNMatClone(A);  // as CVODE's saved Jacobian: a clone of A
    for (long k = 0; k < n * n; ++k) SM_DATA_D(A)[k] = draw(rng), SM_DATA_D(B)[k] = draw(rng);
    if (singular) {
      for (long i = 0; i < n; ++i) SM_ELEMENT_D(A, i, n / 2) = 0.0;
    }
    for (long i = 0; i < n; ++i) NV_Ith_S(x, i) = draw(rng), NV_Ith_S(y, i) = draw(rng);
  }
  ~DenseSet() {
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    SUNMatDestroy(B);
    N_VDestroy(x);
    N_VDestroy(y);
  }
};

using DenseOp = std::function<long(DenseSet&)>;

void expectSameDense(const char* what, const DenseOp& op, bool singular = false) {
  Context c;
  for (KernelIsa isa : testedIsas()) {
    SCOPED_TRACE(isaName(isa));
    // n = 1..10: every remainder of the solve's four columns and the LU's two pivots at a time
    for (long n : {1L, 2L, 3L, 4L, 5L, 6L, 7L, 8L, 9L, 10L, 28L, 45L}) {
      for (unsigned seed = 1; seed <= 10; ++seed) {
        DenseSet p(kLibrary, n, seed, c.ctx, singular), f(isa, n, seed, c.ctx, singular);
        ASSERT_EQ(op(p), op(f)) << what << " n=" << n << " seed=" << seed;
        ASSERT_TRUE(sameBits(SM_DATA_D(p.A), SM_DATA_D(f.A), n * n)) << what << " A n=" << n;
        ASSERT_TRUE(sameBits(SM_DATA_D(p.B), SM_DATA_D(f.B), n * n)) << what << " B n=" << n;
        ASSERT_TRUE(sameBits(NV_DATA_S(p.x), NV_DATA_S(f.x), n)) << what << " x n=" << n;
        ASSERT_TRUE(sameBits(NV_DATA_S(p.y), NV_DATA_S(f.y), n)) << what << " y n=" << n;
        auto* pp = static_cast<SUNLinearSolverContent_Dense>(p.LS->content);
        auto* pf = static_cast<SUNLinearSolverContent_Dense>(f.LS->content);
        ASSERT_EQ(std::memcmp(pp->pivots, pf->pivots, n * sizeof(sunindextype)), 0) << what;
        ASSERT_EQ(SUNLinSolLastFlag(p.LS), SUNLinSolLastFlag(f.LS)) << what;
      }
    }
  }
}

// The AVX2 copies are distinct functions, `best` takes them where the CPU has them; without AVX2
// only the baseline copies are compared with the library (this test then says so, skipped).
TEST(FastSerialOps, EachInstructionSetHasItsOwnCopies) {
  Context c;
  VectorSet base(KernelIsa::baseline, 4, 1, c.ctx), best(KernelIsa::best, 4, 1, c.ctx);
  if (!kernelIsaAvailable(KernelIsa::avx2)) {
    EXPECT_EQ(best.v[0]->ops->nvlinearsum, base.v[0]->ops->nvlinearsum);
    EXPECT_THROW(VectorSet(KernelIsa::avx2, 4, 1, c.ctx), std::invalid_argument);
    GTEST_SKIP() << "no AVX2 on this CPU: only the baseline copies are tested";
  }
  VectorSet wide(KernelIsa::avx2, 4, 1, c.ctx);
  EXPECT_NE(wide.v[0]->ops->nvlinearsum, base.v[0]->ops->nvlinearsum);
  EXPECT_EQ(best.v[0]->ops->nvlinearsum, wide.v[0]->ops->nvlinearsum);
  DenseSet dbase(KernelIsa::baseline, 3, 1, c.ctx, false);
  DenseSet dwide(KernelIsa::avx2, 3, 1, c.ctx, false);
  EXPECT_NE(dwide.LS->ops->solve, dbase.LS->ops->solve);
  EXPECT_NE(dwide.B->ops->copy, dbase.B->ops->copy);  // a clone keeps its original's copies
}

TEST(FastDenseOps, MatrixOperationsAndClones) {
  Context c;
  DenseSet f(KernelIsa::best, 3, 1, c.ctx, false), p(kLibrary, 3, 1, c.ctx, false);
  EXPECT_EQ(f.B->ops->copy, f.A->ops->copy);  // the clone has the fast ops
  EXPECT_NE(p.A->ops->copy, f.A->ops->copy);
  expectSameDense("scaleaddi", [](DenseSet& d) { return long(SUNMatScaleAddI(-0.0421, d.A)); });
  expectSameDense("copy", [](DenseSet& d) { return long(SUNMatCopy(d.B, d.A)); });
  expectSameDense("zero", [](DenseSet& d) { return long(SUNMatZero(d.A)); });
  expectSameDense("scaleadd", [](DenseSet& d) { return long(SUNMatScaleAdd(1.5, d.A, d.B)); });
  expectSameDense("matvec", [](DenseSet& d) { return long(SUNMatMatvec(d.A, d.x, d.y)); });
}

TEST(FastDenseOps, LuFactorisationAndSolve) {
  auto lu = [](DenseSet& d) {
    const long setup = SUNLinSolSetup(d.LS, d.A);
    if (setup != SUNLS_SUCCESS) return setup;
    return 100 + long(SUNLinSolSolve(d.LS, d.A, d.y, d.x, 0.0));
  };
  expectSameDense("setup+solve", lu);
  expectSameDense("singular setup", lu, true);
}

// ---- whole integrations: the library's ops and the fast ones give the same steps

// A stiff nonlinear chain: y_i' = -k_i y_i + y_{i-1}^2 - sin(y_{i+1}), k_i from 1 to 1e4.
constexpr long kN = 12;
int chainRhs(sunrealtype, N_Vector y, N_Vector f, void*) {
  const double* u = NV_DATA_S(y);
  double* du = NV_DATA_S(f);
  for (long i = 0; i < kN; ++i) {
    const double k = std::pow(10.0, 4.0 * i / (kN - 1));
    du[i] = -k * u[i] + (i > 0 ? u[i - 1] * u[i - 1] : 1.0) - (i + 1 < kN ? std::sin(u[i + 1]) : 0.0);
  }
  return 0;
}
int chainJac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void*, N_Vector, N_Vector, N_Vector) {
  const double* u = NV_DATA_S(y);
  SUNMatZero(J);
  for (long i = 0; i < kN; ++i) {
    SM_ELEMENT_D(J, i, i) = -std::pow(10.0, 4.0 * i / (kN - 1));
    if (i > 0) SM_ELEMENT_D(J, i, i - 1) = 2 * u[i - 1];
    if (i + 1 < kN) SM_ELEMENT_D(J, i, i + 1) = -std::cos(u[i + 1]);
  }
  return 0;
}

struct RunResult {
  std::vector<double> y;
  long steps = 0, rhs = 0, setups = 0;
};

RunResult runCvode(Ops fast, int lmm, bool analytic_jac) {
  Context c;
  N_Vector y = N_VNew_Serial(kN, c.ctx);
  if (fast) useFastSerialOps(y, *fast);
  for (long i = 0; i < kN; ++i) NV_Ith_S(y, i) = 0.1 * (i + 1);
  void* mem = CVodeCreate(lmm, c.ctx);
  CVodeInit(mem, chainRhs, 0.0, y);
  CVodeSStolerances(mem, 1e-8, 1e-10);
  SUNMatrix A = SUNDenseMatrix(kN, kN, c.ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, c.ctx);
  if (fast) useFastDenseOps(A, LS, *fast);
  CVodeSetLinearSolver(mem, LS, A);
  if (analytic_jac) CVodeSetJacFn(mem, chainJac);
  CVodeSetMaxNumSteps(mem, 100000);
  double t = 0;
  RunResult r;
  EXPECT_GE(CVode(mem, 5.0, y, &t, CV_NORMAL), 0);
  r.y.assign(NV_DATA_S(y), NV_DATA_S(y) + kN);
  CVodeGetNumSteps(mem, &r.steps);
  CVodeGetNumRhsEvals(mem, &r.rhs);
  CVodeGetNumLinSolvSetups(mem, &r.setups);
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  return r;
}

RunResult runArkodeMass(Ops fast) {  // DIRK with a (constant) mass matrix: both dense solvers
  Context c;
  N_Vector y = N_VNew_Serial(kN, c.ctx);
  if (fast) useFastSerialOps(y, *fast);
  for (long i = 0; i < kN; ++i) NV_Ith_S(y, i) = 0.1 * (i + 1);
  void* mem = ARKStepCreate(nullptr, chainRhs, 0.0, y, c.ctx);
  ARKStepSStolerances(mem, 1e-8, 1e-10);
  SUNMatrix A = SUNDenseMatrix(kN, kN, c.ctx), M = SUNDenseMatrix(kN, kN, c.ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, c.ctx), LSM = SUNLinSol_Dense(y, M, c.ctx);
  if (fast) useFastDenseOps(A, LS, *fast), useFastDenseOps(M, LSM, *fast);
  ARKStepSetLinearSolver(mem, LS, A);
  ARKStepSetJacFn(mem, chainJac);
  ARKStepSetMassLinearSolver(mem, LSM, M, SUNFALSE);
  ARKStepSetMassFn(mem, [](sunrealtype, SUNMatrix Mm, void*, N_Vector, N_Vector, N_Vector) {
    SUNMatZero(Mm);
    for (long i = 0; i < kN; ++i) {
      SM_ELEMENT_D(Mm, i, i) = 2.0 + 0.1 * i;
      if (i > 0) SM_ELEMENT_D(Mm, i, i - 1) = 0.3;
    }
    return 0;
  });
  ARKStepSetMaxNumSteps(mem, 100000);
  double t = 0;
  RunResult r;
  EXPECT_GE(ARKStepEvolve(mem, 2.0, y, &t, ARK_NORMAL), 0);
  r.y.assign(NV_DATA_S(y), NV_DATA_S(y) + kN);
  ARKStepGetNumSteps(mem, &r.steps);
  long fe = 0;
  ARKStepGetNumRhsEvals(mem, &fe, &r.rhs);
  ARKStepGetNumLinSolvSetups(mem, &r.setups);
  ARKStepFree(&mem);
  SUNLinSolFree(LS);
  SUNLinSolFree(LSM);
  SUNMatDestroy(A);
  SUNMatDestroy(M);
  N_VDestroy(y);
  return r;
}

void expectSameRun(const RunResult& p, const RunResult& f) {
  EXPECT_GT(p.steps, 20);
  EXPECT_EQ(p.steps, f.steps);
  EXPECT_EQ(p.rhs, f.rhs);
  EXPECT_EQ(p.setups, f.setups);
  EXPECT_TRUE(sameBits(p.y.data(), f.y.data(), kN));
}

TEST(FastSerialOps, CvodeBdfAndAdamsRunsAreBitForBitTheLibrarys) {
  for (KernelIsa isa : testedIsas()) {
    SCOPED_TRACE(isaName(isa));
    expectSameRun(runCvode(kLibrary, CV_BDF, true), runCvode(isa, CV_BDF, true));
    expectSameRun(runCvode(kLibrary, CV_BDF, false), runCvode(isa, CV_BDF, false));  // DQ Jacobian
    expectSameRun(runCvode(kLibrary, CV_ADAMS, true), runCvode(isa, CV_ADAMS, true));
  }
}

TEST(FastSerialOps, ArkodeImplicitWithMassMatrixIsBitForBitTheLibrarys) {
  for (KernelIsa isa : testedIsas()) {
    SCOPED_TRACE(isaName(isa));
    expectSameRun(runArkodeMass(kLibrary), runArkodeMass(isa));
  }
}

}  // namespace
