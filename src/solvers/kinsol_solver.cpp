#include "lvsim/solvers/kinsol_solver.hpp"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "lvsim/solvers/sundials_callback.hpp"

namespace lvsim {

struct KinsolSolver::Impl {
  NonlinearSystem sys;
  KinsolOptions opt;
  int n;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector u = nullptr, us = nullptr, fs = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  Eigen::VectorXd uk, Fk;  // work copies (the callbacks see Eigen vectors)
  Eigen::MatrixXd J;
  std::string callback_error, kinsol_error;
  long jacobian_evals = 0;

  Impl(NonlinearSystem s, const KinsolOptions& o) : sys(std::move(s)), opt(o), n(sys.size) {}
  ~Impl() {
    if (mem) KINFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector v : {u, us, fs})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {

using Impl = KinsolSolver::Impl;

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("KINSOL setup call ") + call + " failed with flag " + std::to_string(flag));
}

std::string flagName(int flag) {
  char* name = KINGetReturnFlagName(flag);
  std::string s = name ? name : std::to_string(flag);
  std::free(name);
  return s;
}

// A model exception is unrecoverable (-1, its text kept); a non-finite value is recoverable (+1):
// KINSOL's line search then backs off.
extern "C" int kinResidual(N_Vector uu, N_Vector fval, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "residual", [&] {
    d->uk = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(uu), d->n);
    d->sys.residual(d->uk, d->Fk);
    if (d->Fk.size() != d->n) throw std::logic_error("residual of wrong size");
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(fval), d->n) = d->Fk;
    return d->Fk.allFinite() ? 0 : 1;
  });
}

extern "C" int kinJacobian(N_Vector uu, N_Vector, SUNMatrix Jm, void* ud, N_Vector, N_Vector) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "jacobian", [&] {
    d->uk = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(uu), d->n);
    d->sys.jacobian(d->uk, d->J);
    ++d->jacobian_evals;
    if (d->J.rows() != d->n || d->J.cols() != d->n) throw std::logic_error("jacobian of wrong size");
    if (!d->J.allFinite()) return 1;
    Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(Jm), d->n, d->n) = d->J;  // column-major, as SUNDIALS
    return 0;
  });
}

extern "C" void kinErrHandler(int code, const char* module, const char* function, char* msg, void* ud) {
  if (code < 0) static_cast<Impl*>(ud)->kinsol_error = std::string(module) + "::" + function + ": " + msg;
}

double scaledMax(const Eigen::VectorXd& F, const Eigen::VectorXd& fscale, int* worst = nullptr) {
  if (F.size() == 0) return 0;
  Eigen::Index i;
  const double m = (F.cwiseProduct(fscale)).cwiseAbs().maxCoeff(&i);
  if (worst) *worst = static_cast<int>(i);
  return m;
}

}  // namespace

KinsolSolver::KinsolSolver(NonlinearSystem system, const KinsolOptions& o)
    : impl_(std::make_unique<Impl>(std::move(system), o)) {
  Impl& d = *impl_;
  if (d.n <= 0) throw std::invalid_argument("KINSOL: the system has no unknowns");
  if (!d.sys.residual || !d.sys.jacobian) throw std::invalid_argument("KINSOL: residual and jacobian are required");
  if (!(o.fnormtol > 0) || !(o.scsteptol > 0) || o.max_iter <= 0)
    throw std::invalid_argument("KINSOL options: fnormtol, scsteptol and max_iter must be positive");
  check(SUNContext_Create(nullptr, &d.ctx), "SUNContext_Create");
  d.u = N_VNew_Serial(d.n, d.ctx), d.us = N_VNew_Serial(d.n, d.ctx), d.fs = N_VNew_Serial(d.n, d.ctx);
  d.mem = KINCreate(d.ctx);
  if (!d.u || !d.us || !d.fs || !d.mem) throw std::runtime_error("KINSOL: out of memory");
  check(KINInit(d.mem, kinResidual, d.u), "KINInit");
  check(KINSetUserData(d.mem, &d), "KINSetUserData");
  check(KINSetErrHandlerFn(d.mem, kinErrHandler, &d), "KINSetErrHandlerFn");
  d.A = SUNDenseMatrix(d.n, d.n, d.ctx);
  d.LS = SUNLinSol_Dense(d.u, d.A, d.ctx);
  check(KINSetLinearSolver(d.mem, d.LS, d.A), "KINSetLinearSolver");
  check(KINSetJacFn(d.mem, kinJacobian), "KINSetJacFn");
  check(KINSetMaxSetupCalls(d.mem, 1), "KINSetMaxSetupCalls");  // exact Newton: a new Jacobian every iteration
  check(KINSetFuncNormTol(d.mem, o.fnormtol), "KINSetFuncNormTol");
  check(KINSetScaledStepTol(d.mem, o.scsteptol), "KINSetScaledStepTol");
  check(KINSetNumMaxIters(d.mem, o.max_iter), "KINSetNumMaxIters");
}

KinsolSolver::~KinsolSolver() = default;

KinsolResult KinsolSolver::solve(const Eigen::VectorXd& u0, const Eigen::VectorXd& uscale,
                                 const Eigen::VectorXd& fscale) {
  Impl& d = *impl_;
  if (u0.size() != d.n || uscale.size() != d.n || fscale.size() != d.n)
    throw std::invalid_argument("KINSOL: u0 and the scales must have " + std::to_string(d.n) + " entries");
  if (!(uscale.array() > 0).all() || !(fscale.array() > 0).all() || !uscale.allFinite() || !fscale.allFinite())
    throw std::invalid_argument("KINSOL: scales must be positive and finite");
  KinsolResult r;
  d.callback_error.clear(), d.kinsol_error.clear();
  d.jacobian_evals = 0;
  Eigen::VectorXd F0;
  d.sys.residual(u0, F0);
  r.fnorm_initial = scaledMax(F0, fscale);

  // KINSOL's default step bound 1000 ||uscale u0||_2 (at least 1) caps every step from u0 = 0 at
  // scaled length 1; with unknowns scaled to their expected size a full Newton step has length
  // ~sqrt(n), so the bound counts the scale-free size too.
  const double mx = 1000 * std::max(uscale.cwiseProduct(u0).norm(), std::sqrt(static_cast<double>(d.n)));
  check(KINSetMaxNewtonStep(d.mem, mx), "KINSetMaxNewtonStep");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.u), d.n) = u0;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.us), d.n) = uscale;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.fs), d.n) = fscale;
  r.flag = KINSol(d.mem, d.u, d.opt.line_search ? KIN_LINESEARCH : KIN_NONE, d.us, d.fs);
  r.flag_name = flagName(r.flag);
  r.converged = r.flag == KIN_SUCCESS || r.flag == KIN_INITIAL_GUESS_OK;
  r.u = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.u), d.n);
  try {
    d.sys.residual(r.u, r.F);
    r.fnorm = scaledMax(r.F, fscale, &r.worst);
  } catch (const std::exception& e) {
    r.converged = false;
    r.fnorm = std::nan("");
    if (d.callback_error.empty()) d.callback_error = std::string("residual threw: ") + e.what();
  }
  KINGetNumNonlinSolvIters(d.mem, &r.iterations);
  KINGetNumFuncEvals(d.mem, &r.residual_evals);
  KINGetNumBacktrackOps(d.mem, &r.backtracks);
  r.jacobian_evals = d.jacobian_evals;
  r.detail = !d.callback_error.empty() ? d.callback_error : d.kinsol_error;
  return r;
}

}  // namespace lvsim
