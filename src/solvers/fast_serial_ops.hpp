#pragma once
// Optimised copies of the SUNDIALS 6.4.1 kernels the integrators spend their own time in, installed
// through SUNDIALS' ops tables. Why: Debian 12's libsundials is compiled without optimisation (every
// local spilled to the stack; the dense triangular solve costs 21 600 instructions for n = 28), which
// made SUNDIALS' own work about 4x the model's RHS + Jacobian work (docs/performance.md, "Solver
// loop"). The copies perform the same floating-point operations in the same order as
// nvector_serial.c, sunmatrix_dense.c, sunlinsol_dense.c and sundials_dense.c of 6.4.1 (the project
// builds with -ffp-contract=off and without fast-math), so the results are bit for bit those of the
// library (tests/solvers/test_fast_serial_ops.cpp compares them on random data and whole runs).
// The source is solvers/fast_serial_ops.inc, compiled once per instruction set (KernelIsa).
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace lvsim {

// The instruction set the copies run with. Both are compiled from one source with the same
// floating-point operations in the same order; AVX2 (x86-64, when the CPU has it) holds 4 doubles
// per vector instruction instead of SSE2's 2 in the element-wise loops, without FMA. `best` is AVX2
// where available, else the baseline; asking for AVX2 where it is not available throws.
enum class KernelIsa { best, baseline, avx2 };
bool kernelIsaAvailable(KernelIsa isa);

// A serial N_Vector (N_VNew_Serial / N_VMake_Serial): replaces its element-wise operations and
// reductions. N_VClone copies the ops table, so every vector an integrator clones from `v` (call
// this before CVodeInit / ARKStepCreate) uses them. The fused and vector-array ops stay disabled
// (NULL, 6.4.1's default): SUNDIALS' fallbacks then call the replaced scale and linear sum.
void useFastSerialOps(N_Vector v, KernelIsa isa = KernelIsa::best);

// A dense SUNMatrix (SUNDenseMatrix) and, if not null, the SUNLinSol_Dense solver built on it:
// zero, copy, scale-add(-identity), matvec and clone (clones, e.g. CVODE's saved Jacobian, get the
// same ops); the solver's LU setup and triangular solve (same partial pivoting; each entry gets the
// library's operations in the library's order, several columns per pass).
void useFastDenseOps(SUNMatrix A, SUNLinearSolver LS, KernelIsa isa = KernelIsa::best);

}  // namespace lvsim
