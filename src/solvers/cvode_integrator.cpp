#include "lvsim/solvers/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "lvsim/solvers/fast_serial_ops.hpp"
#include "lvsim/solvers/sundials_callback.hpp"

namespace lvsim {

namespace {

bool allFinite(const double* v, int n) {
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

void check(int flag, const char* call) {
  if (flag < 0) {
    throw std::runtime_error(std::string("CVODE setup call ") + call + " failed with flag " +
                             std::to_string(flag));
  }
}

}  // namespace

void validateOptions(const CvodeOptions& o, const HybridOde& model) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("CVODE options: " + what); };
  if (!(o.rtol > 0) || !std::isfinite(o.rtol)) bad("rtol must be positive and finite");
  if (o.atol_vec.empty()) {
    if (!(o.atol > 0) || !std::isfinite(o.atol)) bad("atol must be positive and finite");
  } else {
    if (static_cast<int>(o.atol_vec.size()) != model.size()) {
      bad("atol vector has " + std::to_string(o.atol_vec.size()) + " entries, the model has " +
          std::to_string(model.size()) + " states");
    }
    for (double a : o.atol_vec) {
      if (!(a > 0) || !std::isfinite(a)) bad("every atol entry must be positive and finite");
    }
  }
  const int qmax = o.method == CvodeMethod::bdf ? 5 : 12;
  if (o.max_order < 0 || o.max_order > qmax) {
    bad("max_order must be 0 (default) or 1.." + std::to_string(qmax) + " for this method");
  }
  if (o.stald && o.method != CvodeMethod::bdf) bad("stald applies to BDF only");
  if (o.jacobian == JacobianKind::analytic && !model.hasJacobian()) {
    bad("analytic Jacobian requested but the model has none");
  }
  if (o.nonlinear_solver == NonlinearSolverKind::fixed_point) {
    if (o.linear_solver != LinearSolverKind::dense) bad("fixed_point uses no linear solver (linear_solver is Newton's)");
    if (o.jacobian != JacobianKind::dq) bad("fixed_point uses no Jacobian (jacobian is Newton's)");
    if (o.fixed_point_m < 0 || o.fixed_point_m > model.size()) {
      bad("fixed_point_m must be 0.." + std::to_string(model.size()) + " (at most the state count)");
    }
  } else if (o.fixed_point_m != 0) {
    bad("fixed_point_m applies to the fixed_point nonlinear solver only");
  }
  if (o.linear_solver == LinearSolverKind::klu && o.jacobian != JacobianKind::analytic) {
    bad("klu needs the analytic Jacobian (CVODE has no sparse difference-quotient Jacobian)");
  }
  for (double h : {o.h0, o.hmin, o.hmax}) {
    if (!(h >= 0) || !std::isfinite(h)) bad("h0, hmin and hmax must be >= 0 and finite");
  }
  if (o.hmax > 0 && o.hmin > o.hmax) bad("hmin exceeds hmax");
  if (o.max_steps <= 0) bad("max_steps must be positive");
}

struct CvodeIntegrator::Impl {
  HybridOde& model;
  CvodeOptions opt;
  int n;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;               // interpolation result (allocated once)
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;     // fixed point only (Newton: CVODE's own)
  Eigen::MatrixXd J;                    // the model's dense Jacobian
  Eigen::MatrixXd J_rest;               // KLU: J without the pattern's entries (must be zero)
  std::vector<sunindextype> colptr, rowval;  // fixed CSC pattern (KLU)
  std::string callback_error;           // exception text or non-finite report from a callback
  std::string cvode_error;              // CVODE's last error message
  double t_nonfinite = -std::numeric_limits<double>::infinity();  // last non-finite rhs time
  double t_start = 0, t_last = 0;
  SegmentClock clock;

  Impl(HybridOde& m, const CvodeOptions& o) : model(m), opt(o), n(m.size()) {}
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (dky) N_VDestroy(dky);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  void buildPattern();
  void setupLinearSolver();
  void setupFixedPoint();
  bool newton() const { return opt.nonlinear_solver == NonlinearSolverKind::newton; }
  void updateRoots();
  std::vector<WeightedError> worstComponents() const;
};

namespace {

using Impl = CvodeIntegrator::Impl;

// Model exceptions are fatal (-1) and their message is kept for the SolverFailure. A non-finite
// derivative is recoverable (+1): CVODE retries with a smaller step, which cures an overflow in a
// too-long trial step; a persistent NaN ends, after CVODE's bounded retries, in
// CV_REPTD_RHSFUNC_ERR / CV_FIRST_RHSFUNC_ERR with the report below as detail.
extern "C" int cvRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "rhs", [&] {
    d->model.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    if (allFinite(N_VGetArrayPointer(ydot), d->n)) return 0;
    d->t_nonfinite = t;
    return 1;
  });
}

// A NaN in g would loop the Illinois root finder forever (llnl/sundials #258): fatal.
extern "C" int cvRoots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "witnesses", [&] {
    d->model.witnesses(t, N_VGetArrayPointer(y), g);
    if (allFinite(g, d->model.numWitnesses())) return 0;
    d->callback_error = "witness function returned a non-finite value";
    return -1;
  });
}

int evalJacobian(Impl* d, sunrealtype t, N_Vector y) {
  d->J.setZero();
  d->model.jacobian(t, N_VGetArrayPointer(y), d->J);
  if (d->J.allFinite()) return 0;
  d->callback_error = "jacobian returned a non-finite entry";
  return 1;
}

extern "C" int cvJacDense(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* ud, N_Vector,
                          N_Vector, N_Vector) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "jacobian", [&] {
    const int rc = evalJacobian(d, t, y);
    if (rc == 0) Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(Jm), d->n, d->n) = d->J;
    return rc;
  });
}

extern "C" int cvJacSparse(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* ud, N_Vector,
                           N_Vector, N_Vector) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "jacobian", [&] {
    const int rc = evalJacobian(d, t, y);
    if (rc != 0) return rc;
    Eigen::MatrixXd& rest = d->J_rest;  // what remains after taking the pattern's entries must be zero
    rest = d->J;
    sunindextype* cp = SUNSparseMatrix_IndexPointers(Jm);
    sunindextype* rv = SUNSparseMatrix_IndexValues(Jm);
    sunrealtype* v = SUNSparseMatrix_Data(Jm);
    std::copy(d->colptr.begin(), d->colptr.end(), cp);
    std::copy(d->rowval.begin(), d->rowval.end(), rv);
    for (int j = 0; j < d->n; ++j) {
      for (sunindextype k = d->colptr[j]; k < d->colptr[j + 1]; ++k) {
        v[k] = d->J(d->rowval[k], j);
        rest(d->rowval[k], j) = 0;
      }
    }
    Eigen::Index i, j;
    if (rest.cwiseAbs().maxCoeff(&i, &j) > 0) {
      d->callback_error = "jacobian entry (" + std::to_string(i) + ", " + std::to_string(j) +
                          ") is non-zero outside jacobianPattern()";
      return -1;
    }
    return 0;
  });
}

extern "C" void cvErrHandler(int code, const char* module, const char* function, char* msg,
                             void* ud) {
  auto* d = static_cast<Impl*>(ud);
  const std::string text = std::string(module) + "::" + function + ": " + msg;
  if (code < 0) {
    d->cvode_error = text;
  } else {
    std::fprintf(stderr, "[CVODE warning] %s\n", text.c_str());
  }
}

std::string flagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : std::to_string(flag);
  std::free(name);
  return s;
}

}  // namespace

void Impl::buildPattern() {
  const auto P = model.jacobianPattern();
  if (P.rows() != n || P.cols() != n) {
    throw std::invalid_argument("jacobianPattern() must be " + std::to_string(n) + "x" +
                                std::to_string(n));
  }
  colptr.assign(1, 0);
  rowval.clear();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (P(i, j) || i == j) rowval.push_back(i);  // the diagonal for I - gamma J
    }
    colptr.push_back(static_cast<sunindextype>(rowval.size()));
  }
}

void Impl::setupLinearSolver() {
  J.resize(n, n);
  J_rest.resize(n, n);
  if (opt.linear_solver == LinearSolverKind::dense) {
    A = SUNDenseMatrix(n, n, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
  } else {
    buildPattern();
    A = SUNSparseMatrix(n, n, static_cast<sunindextype>(rowval.size()), CSC_MAT, ctx);
    LS = SUNLinSol_KLU(y, A, ctx);
  }
  if (!A || !LS) throw std::runtime_error("CVODE: cannot create the linear solver");
  if (opt.linear_solver == LinearSolverKind::dense) useFastDenseOps(A, LS);
  check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
  if (opt.jacobian == JacobianKind::analytic) {
    check(CVodeSetJacFn(mem, opt.linear_solver == LinearSolverKind::dense ? cvJacDense : cvJacSparse),
          "CVodeSetJacFn");
  }
}

void Impl::setupFixedPoint() {
  NLS = SUNNonlinSol_FixedPoint(y, opt.fixed_point_m, ctx);  // clones y: its vectors get the fast ops
  if (!NLS) throw std::runtime_error("CVODE: cannot create the fixed-point nonlinear solver");
  check(CVodeSetNonlinearSolver(mem, NLS), "CVodeSetNonlinearSolver");
}

void Impl::updateRoots() {
  const int nr = model.numWitnesses();
  check(CVodeRootInit(mem, nr, cvRoots), "CVodeRootInit");
  if (nr > 0) {
    // RootInit keeps old directions when the count is unchanged: always set them.
    std::vector<int> dir(nr);
    for (int i = 0; i < nr; ++i) dir[i] = model.witnessDirection(i);
    check(CVodeSetRootDirection(mem, dir.data()), "CVodeSetRootDirection");
    // Restarts on the stop begin with a witness at zero (expected; handled by the mode logic).
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }
}

std::vector<WeightedError> Impl::worstComponents() const {
  N_Vector w = N_VClone(y), e = N_VClone(y);
  std::vector<WeightedError> all;
  if (CVodeGetErrWeights(mem, w) == CV_SUCCESS && CVodeGetEstLocalErrors(mem, e) == CV_SUCCESS) {
    const auto names = model.stateNames();
    for (int i = 0; i < n; ++i) {
      const std::string name =
          i < static_cast<int>(names.size()) ? names[i] : "y[" + std::to_string(i) + "]";
      all.push_back({name, std::abs(NV_Ith_S(w, i) * NV_Ith_S(e, i))});
    }
  }
  N_VDestroy(w);
  N_VDestroy(e);
  const size_t k = std::min<size_t>(5, all.size());
  std::partial_sort(all.begin(), all.begin() + k, all.end(),
                    [](const auto& a, const auto& b) { return a.value > b.value; });
  all.resize(k);
  return all;
}

CvodeIntegrator::CvodeIntegrator(HybridOde& model, const CvodeOptions& opt, double t0,
                                 const Eigen::VectorXd& y0)
    : impl_(std::make_unique<Impl>(model, opt)) {
  validateOptions(opt, model);
  Impl& d = *impl_;
  if (y0.size() != d.n) {
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) +
                                " entries, the model has " + std::to_string(d.n));
  }
  check(SUNContext_Create(nullptr, &d.ctx), "SUNContext_Create");
  d.y = N_VNew_Serial(d.n, d.ctx);
  d.dky = N_VNew_Serial(d.n, d.ctx);
  useFastSerialOps(d.y);  // before CVodeInit: CVODE's own vectors are clones of y
  useFastSerialOps(d.dky);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n) = y0;
  d.mem = CVodeCreate(opt.method == CvodeMethod::bdf ? CV_BDF : CV_ADAMS, d.ctx);
  if (!d.mem) throw std::runtime_error("CVodeCreate failed");
  check(CVodeInit(d.mem, cvRhs, t0, d.y), "CVodeInit");
  check(CVodeSetUserData(d.mem, &d), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(d.mem, cvErrHandler, &d), "CVodeSetErrHandlerFn");
  if (opt.atol_vec.empty()) {
    check(CVodeSStolerances(d.mem, opt.rtol, opt.atol), "CVodeSStolerances");
  } else {
    N_Vector a = N_VClone(d.y);
    std::copy(opt.atol_vec.begin(), opt.atol_vec.end(), N_VGetArrayPointer(a));
    const int flag = CVodeSVtolerances(d.mem, opt.rtol, a);
    N_VDestroy(a);
    check(flag, "CVodeSVtolerances");
  }
  if (opt.max_order > 0) check(CVodeSetMaxOrd(d.mem, opt.max_order), "CVodeSetMaxOrd");
  if (opt.stald) check(CVodeSetStabLimDet(d.mem, SUNTRUE), "CVodeSetStabLimDet");
  if (opt.h0 > 0) check(CVodeSetInitStep(d.mem, opt.h0), "CVodeSetInitStep");
  if (opt.hmin > 0) check(CVodeSetMinStep(d.mem, opt.hmin), "CVodeSetMinStep");
  if (opt.hmax > 0) check(CVodeSetMaxStep(d.mem, opt.hmax), "CVodeSetMaxStep");
  if (d.newton()) {
    d.setupLinearSolver();
  } else {
    d.setupFixedPoint();
  }
  d.updateRoots();
  d.t_start = d.t_last = t0;
  d.clock.restart();
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reinit(double t, const Eigen::VectorXd& y) {
  Impl& d = *impl_;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n) = y;
  check(CVodeReInit(d.mem, t, d.y), "CVodeReInit");
  d.updateRoots();
  d.t_start = d.t_last = t;
  d.clock.restart();
  steps_since_output_ = 0;
}

void CvodeIntegrator::setStopTime(double tstop) {
  check(CVodeSetStopTime(impl_->mem, tstop), "CVodeSetStopTime");
}

CvodeReturn CvodeIntegrator::step(double tout, double& t, Eigen::VectorXd& y) {
  Impl& d = *impl_;
  d.callback_error.clear();
  d.cvode_error.clear();
  const long nst_before = numSteps();
  sunrealtype tret = d.t_last;
  const int flag = CVode(d.mem, tout, d.y, &tret, CV_ONE_STEP);
  if (flag < 0) {
    std::string detail = d.callback_error;
    if (!d.cvode_error.empty()) detail += (detail.empty() ? "" : "; ") + d.cvode_error;
    throw failure(flagName(flag), detail);
  }
  d.t_last = t = tret;
  y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n);
  steps_since_output_ += numSteps() - nst_before;
  if (flag == CV_ROOT_RETURN) return CvodeReturn::root;
  if (flag == CV_TSTOP_RETURN) return CvodeReturn::tstop;
  return CvodeReturn::step;
}

void CvodeIntegrator::checkWork() const {
  if (steps_since_output_ > impl_->opt.max_steps) {
    throw failure("CV_TOO_MUCH_WORK", "more than max_steps = " +
                                          std::to_string(impl_->opt.max_steps) +
                                          " internal steps between output times");
  }
}

void CvodeIntegrator::interpolate(double t, Eigen::VectorXd& y) const {
  const Impl& d = *impl_;
  const int flag = CVodeGetDky(d.mem, t, 0, d.dky);
  y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.dky), d.n);
  if (flag < 0) throw failure(flagName(flag), "CVodeGetDky outside the last step");
}

std::vector<int> CvodeIntegrator::rootsFound() const {
  std::vector<int> r(impl_->model.numWitnesses(), 0);
  if (!r.empty()) check(CVodeGetRootInfo(impl_->mem, r.data()), "CVodeGetRootInfo");
  return r;
}

long CvodeIntegrator::numSteps() const {
  long nst = 0;
  CVodeGetNumSteps(impl_->mem, &nst);
  return nst;
}

double CvodeIntegrator::currentTime() const {
  sunrealtype t = impl_->t_last;
  CVodeGetCurrentTime(impl_->mem, &t);
  return t;
}

double CvodeIntegrator::lastStep() const {
  sunrealtype h = 0;
  CVodeGetLastStep(impl_->mem, &h);
  return h;
}

StatMap CvodeIntegrator::segmentStats() const {
  const Impl& d = *impl_;
  void* m = d.mem;
  long v = 0;
  StatMap s;
  auto put = [&](const char* key, int (*get)(void*, long*)) {
    v = 0;
    if (get) get(m, &v);
    s[key] = static_cast<double>(v);
  };
  put("steps", CVodeGetNumSteps);
  put("rhs_evals", CVodeGetNumRhsEvals);
  // Without a linear solver (fixed point) CVLS' getters fail through the error handler: 0.
  put("rhs_evals_ls", d.newton() ? CVodeGetNumLinRhsEvals : nullptr);
  put("jac_evals", d.newton() ? CVodeGetNumJacEvals : nullptr);
  put("lin_setups", CVodeGetNumLinSolvSetups);
  put("err_test_fails", CVodeGetNumErrTestFails);
  put("nonlin_iters", CVodeGetNumNonlinSolvIters);
  put("nonlin_conv_fails", CVodeGetNumNonlinSolvConvFails);
  put("root_evals", CVodeGetNumGEvals);
  put("stab_lim_order_reductions", CVodeGetNumStabLimOrderReds);
  int q = 0;
  CVodeGetLastOrder(m, &q);
  s["last_order"] = q;
  sunrealtype h = 0, h0 = 0;
  CVodeGetLastStep(m, &h);
  CVodeGetActualInitStep(m, &h0);
  s["last_step"] = h;
  s["initial_step"] = h0;
  s["t_start"] = d.t_start;
  s["t_end"] = d.t_last;
  s["wall_time_s"] = d.clock.wallSeconds();
  s["cpu_time_s"] = d.clock.cpuSeconds();
  return s;
}

StepCounters CvodeIntegrator::stepCounters() const {
  void* m = impl_->mem;
  StepCounters c;
  CVodeGetNumSteps(m, &c.steps);
  CVodeGetNumRhsEvals(m, &c.rhs_evals);
  if (impl_->newton()) {  // fixed point: no linear solver, no Jacobian (0)
    CVodeGetNumLinRhsEvals(m, &c.rhs_evals_ls);
    CVodeGetNumJacEvals(m, &c.jac_evals);
  }
  CVodeGetNumErrTestFails(m, &c.err_test_fails);
  CVodeGetNumNonlinSolvConvFails(m, &c.nonlin_conv_fails);
  CVodeGetLastOrder(m, &c.order);
  CVodeGetLastStep(m, &c.h);
  return c;
}

SolverFailure CvodeIntegrator::failure(const std::string& flag, const std::string& detail) const {
  return failure(flag, detail, currentTime());
}

SolverFailure CvodeIntegrator::failure(const std::string& flag, const std::string& detail,
                                       double t) const {
  std::string d = detail;
  if (impl_->t_nonfinite >= currentTime()) {
    std::ostringstream os;
    os.precision(17);
    os << (d.empty() ? "" : "; ") << "rhs returned non-finite derivatives at t = "
       << impl_->t_nonfinite << " (treated as recoverable: CVODE cut the step)";
    d += os.str();
  }
  return SolverFailure(flag, t, impl_->worstComponents(), d);
}

}  // namespace lvsim
