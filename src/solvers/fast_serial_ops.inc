// The kernels of solvers/fast_serial_ops.cpp, included there once per instruction set (inside a
// namespace of its own, under that set's target attribute): the same source, so the same
// operations in the same order for every set. Not a header: include it nowhere else.
//
// Each function below is the 6.4.1 function named in its comment, arithmetic unchanged (branches,
// operand order, accumulation order): SUNDIALS is BSD-3-Clause, (c) 2002-2022 LLNS and SMU.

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

// Partial pivoting of column k of c (rows k..m-1): the first row of largest magnitude.
Index pivotRow(const Real* c, Index k, Index m) {
  Index l = k;
  Real big = std::fabs(c[k]);  // |c[l]|, kept rather than reloaded
  for (Index i = k + 1; i < m; i++) {
    if (std::fabs(c[i]) > big) {
      l = i;
      big = std::fabs(c[i]);
    }
  }
  return l;
}

void swapRows(Real** a, Index n, Index l, Index k) {
  for (Index i = 0; i < n; i++) {
    const Real temp = a[i][l];
    a[i][l] = a[i][k];
    a[i][k] = temp;
  }
}

void scaleBelow(Real* c, Index k, Index m) {  // the multipliers: c[i] / pivot, as c[i] * (1 / pivot)
  const Real mult = 1.0 / c[k];
  for (Index i = k + 1; i < m; i++) c[i] *= mult;
}

// col_j[i] -= a_kj * col_k[i] for the rows i in [from, m) (columns j != k: disjoint).
void eliminate(Real* __restrict col_j, const Real* __restrict col_k, Real a_kj, Index from,
               Index m) {
  for (Index i = from; i < m; i++) col_j[i] -= a_kj * col_k[i];
}

// Eliminations k and k + 1 in one pass: (col_j[i] - a_kj col_k[i]) - a_k1j col_k1[i].
void eliminate2(Real* __restrict col_j, const Real* __restrict col_k, Real a_kj,
                const Real* __restrict col_k1, Real a_k1j, Index from, Index m) {
  for (Index i = from; i < m; i++) col_j[i] = (col_j[i] - a_kj * col_k[i]) - a_k1j * col_k1[i];
}

// SUNDlsMat_denseGETRF, two pivots at a time: pivot k, its elimination in column k + 1 only, pivot
// k + 1, then both eliminations in each later column j in one pass over its rows. Every entry gets
// the same subtractions in the same order as in the library's loop (elimination k, then k + 1),
// row swaps commute with the pending elimination k (rows > k only, column k swapped alike), and a
// zero pivot k + 1 completes elimination k first: the same matrix, pivots and return value.
Index denseGETRF(Real** a, Index m, Index n, Index* p) {
  Index k = 0;
  for (; k + 1 < n; k += 2) {
    Real* c0 = a[k];
    Real* c1 = a[k + 1];
    Index l = pivotRow(c0, k, m);
    p[k] = l;
    if (c0[l] == 0.0) return k + 1;
    if (l != k) swapRows(a, n, l, k);
    scaleBelow(c0, k, m);
    const Real a_k1 = c1[k];
    if (a_k1 != 0.0) eliminate(c1, c0, a_k1, k + 1, m);
    l = pivotRow(c1, k + 1, m);
    p[k + 1] = l;
    if (c1[l] == 0.0) {  // elimination k of the later columns, then fail as the library does
      for (Index j = k + 2; j < n; j++) {
        const Real a_kj = a[j][k];
        if (a_kj != 0.0) eliminate(a[j], c0, a_kj, k + 1, m);
      }
      return k + 2;
    }
    if (l != k + 1) swapRows(a, n, l, k + 1);
    scaleBelow(c1, k + 1, m);
    for (Index j = k + 2; j < n; j++) {
      Real* cj = a[j];
      const Real a_kj = cj[k];
      if (a_kj != 0.0) cj[k + 1] -= a_kj * c0[k + 1];
      const Real a_k1j = cj[k + 1];  // after elimination k, as the library reads it
      if (a_kj != 0.0 && a_k1j != 0.0) {
        eliminate2(cj, c0, a_kj, c1, a_k1j, k + 2, m);
      } else if (a_kj != 0.0) {
        eliminate(cj, c0, a_kj, k + 2, m);
      } else if (a_k1j != 0.0) {
        eliminate(cj, c1, a_k1j, k + 2, m);
      }
    }
  }
  if (k < n) {  // the last column of an odd n: its pivot, nothing left to eliminate
    Real* c0 = a[k];
    const Index l = pivotRow(c0, k, m);
    p[k] = l;
    if (c0[l] == 0.0) return k + 1;
    if (l != k) swapRows(a, n, l, k);
    scaleBelow(c0, k, m);
  }
  return 0;
}

// Forward and back substitution four columns at a time: every b[i] receives the same
// subtractions in the same column order as the library's one-column loops (and the same divisions),
// only b[i] stays in a register across the four columns instead of going through memory.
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
  Index k = 0;
  for (; k + 4 < n; k += 4) {  // L y = b, columns k..k+3 (rows below k + 3 exist)
    const Real* __restrict c0 = a[k];
    const Real* __restrict c1 = a[k + 1];
    const Real* __restrict c2 = a[k + 2];
    const Real* __restrict c3 = a[k + 3];
    Real* __restrict bb = b;
    const Real b0 = bb[k];
    const Real b1 = bb[k + 1] - c0[k + 1] * b0;
    const Real b2 = (bb[k + 2] - c0[k + 2] * b0) - c1[k + 2] * b1;
    const Real b3 = ((bb[k + 3] - c0[k + 3] * b0) - c1[k + 3] * b1) - c2[k + 3] * b2;
    bb[k + 1] = b1;
    bb[k + 2] = b2;
    bb[k + 3] = b3;
    for (Index i = k + 4; i < n; i++)
      bb[i] = (((bb[i] - c0[i] * b0) - c1[i] * b1) - c2[i] * b2) - c3[i] * b3;
  }
  for (; k < n - 1; k++) {  // the remaining columns of L y = b
    const Real* __restrict col_k = a[k];
    Real* __restrict bb = b;
    const Real bk = bb[k];  // b[i], i > k, never aliases b[k]
    for (Index i = k + 1; i < n; i++) bb[i] -= col_k[i] * bk;
  }
  k = n - 1;
  for (; k - 3 > 0; k -= 4) {  // U x = y, columns k..k-3 (all > 0)
    const Real* __restrict c0 = a[k];
    const Real* __restrict c1 = a[k - 1];
    const Real* __restrict c2 = a[k - 2];
    const Real* __restrict c3 = a[k - 3];
    Real* __restrict bb = b;
    const Real x0 = bb[k] / c0[k];
    const Real x1 = (bb[k - 1] - c0[k - 1] * x0) / c1[k - 1];
    const Real x2 = ((bb[k - 2] - c0[k - 2] * x0) - c1[k - 2] * x1) / c2[k - 2];
    const Real x3 = (((bb[k - 3] - c0[k - 3] * x0) - c1[k - 3] * x1) - c2[k - 3] * x2) / c3[k - 3];
    bb[k] = x0;
    bb[k - 1] = x1;
    bb[k - 2] = x2;
    bb[k - 3] = x3;
    for (Index i = 0; i < k - 3; i++)
      bb[i] = (((bb[i] - c0[i] * x0) - c1[i] * x1) - c2[i] * x2) - c3[i] * x3;
  }
  for (; k > 0; k--) {  // the remaining columns of U x = y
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

// ---- the ops tables

void installVectorOps(N_Vector_Ops o) {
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

void installSolverOps(SUNLinearSolver LS) {
  LS->ops->setup = lsSetup;
  LS->ops->solve = lsSolve;
}
