#include "lvsim/solvers/fast_serial_ops.hpp"

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cfloat>
#include <cmath>
#include <stdexcept>

// The x86-64 AVX2 copy: the same source under target("avx2"), which widens the vectorised
// element-wise loops to 4 doubles. No FMA (a separate target feature, and -ffp-contract=off), no
// reassociation (no fast-math): each element gets the same IEEE operations, so both copies give
// the same bits (tests/solvers/test_fast_serial_ops.cpp runs every op and integration with each).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LVSIM_FAST_OPS_AVX2 1
#endif

namespace lvsim {

namespace {

using Real = sunrealtype;
using Index = sunindextype;

namespace baseline {
#include "lvsim/solvers/fast_serial_ops.inc"
}  // namespace baseline

#ifdef LVSIM_FAST_OPS_AVX2
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace avx2 {
#include "lvsim/solvers/fast_serial_ops.inc"
}  // namespace avx2
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

struct Installers {
  void (*vector)(N_Vector_Ops);
  void (*matrix)(SUNMatrix);
  void (*solver)(SUNLinearSolver);
};

const Installers& installers(KernelIsa isa) {
  static const Installers base{baseline::installVectorOps, baseline::installMatrixOps,
                               baseline::installSolverOps};
  if (isa == KernelIsa::baseline) return base;
  if (!kernelIsaAvailable(KernelIsa::avx2)) {
    if (isa == KernelIsa::avx2) {
      throw std::invalid_argument("fast_serial_ops: no AVX2 kernels on this CPU or build");
    }
    return base;
  }
#ifdef LVSIM_FAST_OPS_AVX2
  static const Installers wide{avx2::installVectorOps, avx2::installMatrixOps,
                               avx2::installSolverOps};
  return wide;
#else
  return base;  // not reached: kernelIsaAvailable(avx2) is false
#endif
}

}  // namespace

bool kernelIsaAvailable(KernelIsa isa) {
  if (isa != KernelIsa::avx2) return true;
#ifdef LVSIM_FAST_OPS_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

void useFastSerialOps(N_Vector v, KernelIsa isa) {
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) {
    throw std::invalid_argument("useFastSerialOps: not a serial N_Vector");
  }
  installers(isa).vector(v->ops);
}

void useFastDenseOps(SUNMatrix A, SUNLinearSolver LS, KernelIsa isa) {
  if (SUNMatGetID(A) != SUNMATRIX_DENSE || (LS && SUNLinSolGetID(LS) != SUNLINEARSOLVER_DENSE)) {
    throw std::invalid_argument("useFastDenseOps: not a dense matrix and SUNLinSol_Dense");
  }
  const Installers& k = installers(isa);
  k.matrix(A);
  if (LS) k.solver(LS);
}

}  // namespace lvsim
