#include "lvsim/solvers/fast_serial_ops.hpp"

// Each function below is the 6.4.1 function named in its comment, arithmetic unchanged (branches,
// operand order, accumulation order): SUNDIALS is BSD-3-Clause, (c) 2002-2022 LLNS and SMU.
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cfloat>
#include <cmath>
#include <stdexcept>

namespace lvsim {

namespace {

using Real = sunrealtype;
using Index = sunindextype;

Index len(N_Vector v) { return NV_LENGTH_S(v); }
Real* data(N_Vector v) { return NV_DATA_S(v); }

// ---- nvector_serial.c: the private special cases of N_VLinearSum / N_VScale

void vCopy(N_Vector x, N_Vector z) {
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = xd[i];
}

void vNeg(N_Vector x, N_Vector z) {
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = -xd[i];
}

void vScaleBy(Real a, N_Vector x) {
  const Index N = len(x);
  Real* xd = data(x);
  for (Index i = 0; i < N; i++) xd[i] *= a;
}

void vaxpy(Real a, N_Vector x, N_Vector y) {  // Vaxpy_Serial: y <- a x + y
  const Index N = len(x);
  const Real* xd = data(x);
  Real* yd = data(y);
  if (a == 1.0) {
    for (Index i = 0; i < N; i++) yd[i] += xd[i];
    return;
  }
  if (a == -1.0) {
    for (Index i = 0; i < N; i++) yd[i] -= xd[i];
    return;
  }
  for (Index i = 0; i < N; i++) yd[i] += a * xd[i];
}

// z[i] = f(x[i], y[i]) for VSum, VDiff, VScaleSum, VScaleDiff, VLin1, VLin2 and the general case.
template <class F>
void vBinary(N_Vector x, N_Vector y, N_Vector z, F f) {
  const Index N = len(x);
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = f(xd[i], yd[i]);
}

// ---- nvector_serial.c: standard operations

void linearSum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {  // N_VLinearSum_Serial
  bool test;
  if ((b == 1.0) && (z == y)) return vaxpy(a, x, y);
  if ((a == 1.0) && (z == x)) return vaxpy(b, y, x);
  if ((a == 1.0) && (b == 1.0)) return vBinary(x, y, z, [](Real p, Real q) { return p + q; });
  if ((test = ((a == 1.0) && (b == -1.0))) || ((a == -1.0) && (b == 1.0))) {
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return vBinary(v2, v1, z, [](Real p, Real q) { return p - q; });  // VDiff(v2, v1)
  }
  if ((test = (a == 1.0)) || (b == 1.0)) {
    const Real c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return vBinary(v1, v2, z, [c](Real p, Real q) { return (c * p) + q; });  // VLin1
  }
  if ((test = (a == -1.0)) || (b == -1.0)) {
    const Real c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return vBinary(v1, v2, z, [c](Real p, Real q) { return (c * p) - q; });  // VLin2
  }
  if (a == b) return vBinary(x, y, z, [a](Real p, Real q) { return a * (p + q); });   // VScaleSum
  if (a == -b) return vBinary(x, y, z, [a](Real p, Real q) { return a * (p - q); });  // VScaleDiff
  vBinary(x, y, z, [a, b](Real p, Real q) { return (a * p) + (b * q); });
}

void constant(Real c, N_Vector z) {  // N_VConst_Serial
  const Index N = len(z);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = c;
}

void prod(N_Vector x, N_Vector y, N_Vector z) {  // N_VProd_Serial
  vBinary(x, y, z, [](Real p, Real q) { return p * q; });
}

void div(N_Vector x, N_Vector y, N_Vector z) {  // N_VDiv_Serial
  vBinary(x, y, z, [](Real p, Real q) { return p / q; });
}

void scale(Real c, N_Vector x, N_Vector z) {  // N_VScale_Serial
  if (z == x) return vScaleBy(c, x);
  if (c == 1.0) return vCopy(x, z);
  if (c == -1.0) return vNeg(x, z);
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {  // N_VAbs_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = std::fabs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {  // N_VInv_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = 1.0 / xd[i];
}

void addConst(N_Vector x, Real b, N_Vector z) {  // N_VAddConst_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = xd[i] + b;
}

Real dotProd(N_Vector x, N_Vector y) {  // N_VDotProd_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  const Real* yd = data(y);
  Real sum = 0.0;
  for (Index i = 0; i < N; i++) sum += xd[i] * yd[i];
  return sum;
}

Real maxNorm(N_Vector x) {  // N_VMaxNorm_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real max = 0.0;
  for (Index i = 0; i < N; i++) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

Real wSqrSumLocal(N_Vector x, N_Vector w) {  // N_VWSqrSumLocal_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  const Real* wd = data(w);
  Real sum = 0.0;
  for (Index i = 0; i < N; i++) {
    const Real prodi = xd[i] * wd[i];
    sum += prodi * prodi;
  }
  return sum;
}

Real wSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {  // N_VWSqrSumMaskLocal_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  const Real* wd = data(w);
  const Real* idd = data(id);
  Real sum = 0.0;
  for (Index i = 0; i < N; i++) {
    if (idd[i] > 0.0) {
      const Real prodi = xd[i] * wd[i];
      sum += prodi * prodi;
    }
  }
  return sum;
}

Real sunSqrt(Real x) { return x <= 0.0 ? 0.0 : std::sqrt(x); }  // SUNRsqrt

Real wrmsNorm(N_Vector x, N_Vector w) {  // N_VWrmsNorm_Serial
  return sunSqrt(wSqrSumLocal(x, w) / static_cast<Real>(len(x)));
}

Real wrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {  // N_VWrmsNormMask_Serial
  return sunSqrt(wSqrSumMaskLocal(x, w, id) / static_cast<Real>(len(x)));
}

Real wl2Norm(N_Vector x, N_Vector w) { return sunSqrt(wSqrSumLocal(x, w)); }  // N_VWL2Norm_Serial

Real minimum(N_Vector x) {  // N_VMin_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real min = xd[0];
  for (Index i = 1; i < N; i++) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

Real l1Norm(N_Vector x) {  // N_VL1Norm_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real sum = 0.0;
  for (Index i = 0; i < N; i++) sum += std::fabs(xd[i]);
  return sum;
}

void compare(Real c, N_Vector x, N_Vector z) {  // N_VCompare_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < N; i++) zd[i] = (std::fabs(xd[i]) >= c) ? 1.0 : 0.0;
}

booleantype invTest(N_Vector x, N_Vector z) {  // N_VInvTest_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  booleantype no_zero_found = SUNTRUE;
  for (Index i = 0; i < N; i++) {
    if (xd[i] == 0.0)
      no_zero_found = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return no_zero_found;
}

booleantype constrMask(N_Vector c, N_Vector x, N_Vector m) {  // N_VConstrMask_Serial
  const Index N = len(x);
  const Real* xd = data(x);
  const Real* cd = data(c);
  Real* md = data(m);
  Real temp = 0.0;
  for (Index i = 0; i < N; i++) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    const bool test = (std::fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
                      (std::fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0);
    if (test) temp = md[i] = 1.0;
  }
  return (temp == 1.0) ? SUNFALSE : SUNTRUE;
}

Real minQuotient(N_Vector num, N_Vector denom) {  // N_VMinQuotient_Serial
  const Index N = len(num);
  const Real* nd = data(num);
  const Real* dd = data(denom);
  bool notEvenOnce = true;
  Real min = DBL_MAX;  // BIG_REAL
  for (Index i = 0; i < N; i++) {
    if (dd[i] == 0.0) continue;
    if (!notEvenOnce) {
      const Real q = nd[i] / dd[i];
      min = min < q ? min : q;  // SUNMIN(min, q)
    } else {
      min = nd[i] / dd[i];
      notEvenOnce = false;
    }
  }
  return min;
}

// ---- sunmatrix_dense.c

bool compatible(SUNMatrix A, SUNMatrix B) {  // compatibleMatrices
  return SUNMatGetID(A) == SUNMATRIX_DENSE && SUNMatGetID(B) == SUNMATRIX_DENSE &&
         SM_ROWS_D(A) == SM_ROWS_D(B) && SM_COLUMNS_D(A) == SM_COLUMNS_D(B);
}

void installMatrixOps(SUNMatrix A);

SUNMatrix matClone(SUNMatrix A) {  // SUNMatClone_Dense, then the same ops as A
  SUNMatrix B = SUNMatClone_Dense(A);
  if (B) installMatrixOps(B);
  return B;
}

int matZero(SUNMatrix A) {  // SUNMatZero_Dense
  Real* Adata = SM_DATA_D(A);
  const Index n = SM_LDATA_D(A);
  for (Index i = 0; i < n; i++) Adata[i] = 0.0;
  return SUNMAT_SUCCESS;
}

int matCopy(SUNMatrix A, SUNMatrix B) {  // SUNMatCopy_Dense: B = A
  if (!compatible(A, B)) return SUNMAT_ILL_INPUT;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; j++) {
    const Real* a = SM_COLUMN_D(A, j);
    Real* b = SM_COLUMN_D(B, j);
    for (Index i = 0; i < M; i++) b[i] = a[i];
  }
  return SUNMAT_SUCCESS;
}

int matScaleAddI(Real c, SUNMatrix A) {  // SUNMatScaleAddI_Dense: A = c A + I
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; j++) {
    Real* a = SM_COLUMN_D(A, j);
    for (Index i = 0; i < M; i++) a[i] *= c;
    if (j < M) a[j] += 1.0;  // (c a_jj) + 1, as the library's per-element loop
  }
  return SUNMAT_SUCCESS;
}

int matScaleAdd(Real c, SUNMatrix A, SUNMatrix B) {  // SUNMatScaleAdd_Dense: A = c A + B
  if (!compatible(A, B)) return SUNMAT_ILL_INPUT;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index j = 0; j < N; j++) {
    Real* a = SM_COLUMN_D(A, j);
    const Real* b = SM_COLUMN_D(B, j);
    for (Index i = 0; i < M; i++) a[i] = c * a[i] + b[i];
  }
  return SUNMAT_SUCCESS;
}

int matVec(SUNMatrix A, N_Vector x, N_Vector y) {  // SUNMatMatvec_Dense: y = A x
  if (!x->ops->nvgetarraypointer || !y->ops->nvgetarraypointer ||
      N_VGetLength(x) != SM_COLUMNS_D(A) || N_VGetLength(y) != SM_ROWS_D(A)) {
    return SUNMAT_ILL_INPUT;  // compatibleMatrixAndVectors
  }
  const Real* xd = N_VGetArrayPointer(x);
  Real* yd = N_VGetArrayPointer(y);
  if ((xd == nullptr) || (yd == nullptr) || (xd == yd)) return SUNMAT_MEM_FAIL;
  const Index M = SM_ROWS_D(A), N = SM_COLUMNS_D(A);
  for (Index i = 0; i < M; i++) yd[i] = 0.0;
  for (Index j = 0; j < N; j++) {
    const Real* col_j = SM_COLUMN_D(A, j);
    for (Index i = 0; i < M; i++) yd[i] += col_j[i] * xd[j];
  }
  return SUNMAT_SUCCESS;
}

void installMatrixOps(SUNMatrix A) {
  A->ops->clone = matClone;
  A->ops->zero = matZero;
  A->ops->copy = matCopy;
  A->ops->scaleadd = matScaleAdd;
  A->ops->scaleaddi = matScaleAddI;
  A->ops->matvec = matVec;
}

// ---- sundials_dense.c: LU with partial pivoting on the column array a (m x n), pivots p

Index denseGETRF(Real** a, Index m, Index n, Index* p) {  // SUNDlsMat_denseGETRF
  for (Index k = 0; k < n; k++) {
    Real* col_k = a[k];
    Index l = k;  // pivot row
    for (Index i = k + 1; i < m; i++)
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    if (l != k) {
      for (Index i = 0; i < n; i++) {
        const Real temp = a[i][l];
        a[i][l] = a[i][k];
        a[i][k] = temp;
      }
    }
    const Real mult = 1.0 / col_k[k];
    for (Index i = k + 1; i < m; i++) col_k[i] *= mult;
    for (Index j = k + 1; j < n; j++) {
      Real* __restrict col_j = a[j];  // columns j != k: disjoint
      const Real* __restrict ck = col_k;
      const Real a_kj = col_j[k];
      if (a_kj != 0.0) {
        for (Index i = k + 1; i < m; i++) col_j[i] -= a_kj * ck[i];
      }
    }
  }
  return 0;
}

void denseGETRS(Real** a, Index n, const Index* p, Real* b) {  // SUNDlsMat_denseGETRS
  for (Index k = 0; k < n; k++) {
    const Index pk = p[k];
    if (pk != k) {
      const Real tmp = b[k];
      b[k] = b[pk];
      b[pk] = tmp;
    }
  }
  // b (the solution vector's data) is never a column of the matrix.
  for (Index k = 0; k < n - 1; k++) {  // L y = b
    const Real* __restrict col_k = a[k];
    Real* __restrict bb = b;
    const Real bk = bb[k];  // b[i], i > k, never aliases b[k]
    for (Index i = k + 1; i < n; i++) bb[i] -= col_k[i] * bk;
  }
  for (Index k = n - 1; k > 0; k--) {  // U x = y
    const Real* __restrict col_k = a[k];
    Real* __restrict bb = b;
    bb[k] /= col_k[k];
    const Real bk = bb[k];  // b[i], i < k, never aliases b[k]
    for (Index i = 0; i < k; i++) bb[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

// ---- sunlinsol_dense.c

SUNLinearSolverContent_Dense content(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content);
}

int lsSetup(SUNLinearSolver S, SUNMatrix A) {  // SUNLinSolSetup_Dense
  if ((A == nullptr) || (S == nullptr)) return SUNLS_MEM_NULL;
  if (SUNMatGetID(A) != SUNMATRIX_DENSE) {
    content(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  Real** A_cols = SUNDenseMatrix_Cols(A);
  Index* pivots = content(S)->pivots;
  if ((A_cols == nullptr) || (pivots == nullptr)) {
    content(S)->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  content(S)->last_flag =
      denseGETRF(A_cols, SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A), pivots);
  if (content(S)->last_flag > 0) return SUNLS_LUFACT_FAIL;
  return SUNLS_SUCCESS;
}

int lsSolve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, Real) {  // SUNLinSolSolve_Dense
  if ((A == nullptr) || (S == nullptr) || (x == nullptr) || (b == nullptr)) return SUNLS_MEM_NULL;
  N_VScale(1.0, b, x);
  Real** A_cols = SUNDenseMatrix_Cols(A);
  Real* xdata = N_VGetArrayPointer(x);
  Index* pivots = content(S)->pivots;
  if ((A_cols == nullptr) || (xdata == nullptr) || (pivots == nullptr)) {
    content(S)->last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  denseGETRS(A_cols, SUNDenseMatrix_Rows(A), pivots, xdata);
  content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}  // namespace

void useFastSerialOps(N_Vector v) {
  if (N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) {
    throw std::invalid_argument("useFastSerialOps: not a serial N_Vector");
  }
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linearSum;
  o->nvconst = constant;
  o->nvprod = prod;
  o->nvdiv = div;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inv;
  o->nvaddconst = addConst;
  o->nvdotprod = o->nvdotprodlocal = dotProd;
  o->nvmaxnorm = o->nvmaxnormlocal = maxNorm;
  o->nvwrmsnorm = wrmsNorm;
  o->nvwrmsnormmask = wrmsNormMask;
  o->nvmin = o->nvminlocal = minimum;
  o->nvwl2norm = wl2Norm;
  o->nvl1norm = o->nvl1normlocal = l1Norm;
  o->nvcompare = compare;
  o->nvinvtest = o->nvinvtestlocal = invTest;
  o->nvconstrmask = o->nvconstrmasklocal = constrMask;
  o->nvminquotient = o->nvminquotientlocal = minQuotient;
  o->nvwsqrsumlocal = wSqrSumLocal;
  o->nvwsqrsummasklocal = wSqrSumMaskLocal;
}

void useFastDenseOps(SUNMatrix A, SUNLinearSolver LS) {
  if (SUNMatGetID(A) != SUNMATRIX_DENSE || (LS && SUNLinSolGetID(LS) != SUNLINEARSOLVER_DENSE)) {
    throw std::invalid_argument("useFastDenseOps: not a dense matrix and SUNLinSol_Dense");
  }
  installMatrixOps(A);
  if (LS) {
    LS->ops->setup = lsSetup;
    LS->ops->solve = lsSolve;
  }
}

}  // namespace lvsim
