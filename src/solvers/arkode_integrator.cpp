#include "lvsim/solvers/arkode_integrator.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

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

struct TableId {
  const char* name;
  int id;
};
#define LVSIM_TABLE(x) {#x, x}
const TableId kErk[] = {
    LVSIM_TABLE(ARKODE_HEUN_EULER_2_1_2),     LVSIM_TABLE(ARKODE_BOGACKI_SHAMPINE_4_2_3),
    LVSIM_TABLE(ARKODE_ARK324L2SA_ERK_4_2_3), LVSIM_TABLE(ARKODE_ZONNEVELD_5_3_4),
    LVSIM_TABLE(ARKODE_ARK436L2SA_ERK_6_3_4), LVSIM_TABLE(ARKODE_SAYFY_ABURUB_6_3_4),
    LVSIM_TABLE(ARKODE_CASH_KARP_6_4_5),      LVSIM_TABLE(ARKODE_FEHLBERG_6_4_5),
    LVSIM_TABLE(ARKODE_DORMAND_PRINCE_7_4_5), LVSIM_TABLE(ARKODE_ARK548L2SA_ERK_8_4_5),
    LVSIM_TABLE(ARKODE_VERNER_8_5_6),         LVSIM_TABLE(ARKODE_FEHLBERG_13_7_8),
    LVSIM_TABLE(ARKODE_KNOTH_WOLKE_3_3),      LVSIM_TABLE(ARKODE_ARK437L2SA_ERK_7_3_4),
    LVSIM_TABLE(ARKODE_ARK548L2SAb_ERK_8_4_5)};
const TableId kDirk[] = {
    LVSIM_TABLE(ARKODE_SDIRK_2_1_2),           LVSIM_TABLE(ARKODE_BILLINGTON_3_3_2),
    LVSIM_TABLE(ARKODE_TRBDF2_3_3_2),          LVSIM_TABLE(ARKODE_KVAERNO_4_2_3),
    LVSIM_TABLE(ARKODE_ARK324L2SA_DIRK_4_2_3), LVSIM_TABLE(ARKODE_CASH_5_2_4),
    LVSIM_TABLE(ARKODE_CASH_5_3_4),            LVSIM_TABLE(ARKODE_SDIRK_5_3_4),
    LVSIM_TABLE(ARKODE_KVAERNO_5_3_4),         LVSIM_TABLE(ARKODE_ARK436L2SA_DIRK_6_3_4),
    LVSIM_TABLE(ARKODE_KVAERNO_7_4_5),         LVSIM_TABLE(ARKODE_ARK548L2SA_DIRK_8_4_5),
    LVSIM_TABLE(ARKODE_ARK437L2SA_DIRK_7_3_4), LVSIM_TABLE(ARKODE_ARK548L2SAb_DIRK_8_4_5),
    LVSIM_TABLE(ARKODE_ESDIRK324L2SA_4_2_3),   LVSIM_TABLE(ARKODE_ESDIRK325L2SA_5_2_3),
    LVSIM_TABLE(ARKODE_ESDIRK32I5L2SA_5_2_3),  LVSIM_TABLE(ARKODE_ESDIRK436L2SA_6_3_4),
    LVSIM_TABLE(ARKODE_ESDIRK43I6L2SA_6_3_4),  LVSIM_TABLE(ARKODE_QESDIRK436L2SA_6_3_4),
    LVSIM_TABLE(ARKODE_ESDIRK437L2SA_7_3_4),   LVSIM_TABLE(ARKODE_ESDIRK547L2SA_7_4_5),
    LVSIM_TABLE(ARKODE_ESDIRK547L2SA2_7_4_5)};
#undef LVSIM_TABLE

void orders(ARKodeButcherTable b, ArkodeTable& t) {
  t.order = b->q;
  t.embedded_order = b->d ? b->p : 0;
  ARKodeButcherTable_Free(b);
}

std::vector<ArkodeTable> buildTables() {
  std::vector<ArkodeTable> out;
  for (const TableId& e : kErk) {
    ArkodeTable t{e.name, ArkodeTableKind::erk, 0, 0, -1, e.id};
    orders(ARKodeButcherTable_LoadERK(static_cast<ARKODE_ERKTableID>(e.id)), t);
    out.push_back(t);
  }
  for (const TableId& d : kDirk) {
    ArkodeTable t{d.name, ArkodeTableKind::dirk, 0, 0, d.id, -1};
    orders(ARKodeButcherTable_LoadDIRK(static_cast<ARKODE_DIRKTableID>(d.id)), t);
    out.push_back(t);
  }
  // The ARK ImEx pairs: a DIRK named ..._DIRK_S_P_Q whose ERK partner is ..._ERK_S_P_Q.
  for (const TableId& d : kDirk) {
    std::string name = d.name;
    const auto pos = name.find("_DIRK_");
    if (pos == std::string::npos) continue;
    const std::string erk = name.substr(0, pos) + "_ERK_" + name.substr(pos + 6);
    for (const TableId& e : kErk) {
      if (erk != e.name) continue;
      ArkodeTable t{name.erase(pos, 5), ArkodeTableKind::imex, 0, 0, d.id, e.id};
      orders(ARKodeButcherTable_LoadDIRK(static_cast<ARKODE_DIRKTableID>(d.id)), t);
      out.push_back(t);
    }
  }
  return out;
}

}  // namespace

const std::vector<ArkodeTable>& arkodeTables() {
  static const std::vector<ArkodeTable> tables = buildTables();
  return tables;
}

const ArkodeTable* findArkodeTable(const std::string& name) {
  for (const ArkodeTable& t : arkodeTables())
    if (t.name == name) return &t;
  return nullptr;
}

std::string arkodeTableList() {
  std::string s;
  for (const ArkodeTable& t : arkodeTables()) s += (s.empty() ? "" : ", ") + t.name;
  return s;
}

void validateOptions(const ArkodeOptions& o, HybridOde& model) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("ARKODE options: " + what); };
  const ArkodeTable* t = findArkodeTable(o.table);
  if (!t) bad("unknown table '" + o.table + "' (known: " + arkodeTableList() + ")");
  if (!(o.rtol > 0) || !std::isfinite(o.rtol)) bad("rtol must be positive and finite");
  if (o.atol_vec.empty()) {
    if (!(o.atol > 0) || !std::isfinite(o.atol)) bad("atol must be positive and finite");
  } else {
    if (static_cast<int>(o.atol_vec.size()) != model.size())
      bad("atol vector has " + std::to_string(o.atol_vec.size()) + " entries, the model has " +
          std::to_string(model.size()) + " states");
    for (double a : o.atol_vec)
      if (!(a > 0) || !std::isfinite(a)) bad("every atol entry must be positive and finite");
  }
  if (!(o.fixed_step >= 0) || !std::isfinite(o.fixed_step)) bad("fixed_step must be >= 0 and finite");
  if (o.fixed_step == 0 && t->embedded_order == 0)
    bad("table " + t->name + " has no embedding: it needs fixed_step > 0");
  for (double h : {o.h0, o.hmin, o.hmax})
    if (!(h >= 0) || !std::isfinite(h)) bad("h0, hmin and hmax must be >= 0 and finite");
  if (o.hmax > 0 && o.hmin > o.hmax) bad("hmin exceeds hmax");
  if (o.max_steps <= 0) bad("max_steps must be positive");
}

struct ArkodeIntegrator::Impl {
  HybridOde& model;
  MassMatrixForm* form;  // null (no form, or mass_matrix = false): M = I and F = rhs
  ArkodeOptions opt;
  const ArkodeTable& table;
  int n;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;  // interpolation result (allocated once)
  SUNMatrix A = nullptr, MM = nullptr;
  SUNLinearSolver LS = nullptr, LSM = nullptr;
  Eigen::MatrixXd M;
  Eigen::VectorXd zero, F0;  // ImEx: F(t, 0)
  std::string callback_error, arkode_error;
  double t_nonfinite = -std::numeric_limits<double>::infinity();
  double t_start = 0, t_last = 0;
  SegmentClock clock;

  Impl(HybridOde& m, const ArkodeOptions& o)
      : model(m), form(o.mass_matrix ? m.massMatrixForm() : nullptr), opt(o), table(*findArkodeTable(o.table)), n(m.size()),
        zero(Eigen::VectorXd::Zero(m.size())), F0(m.size()) {}
  ~Impl() {
    if (mem) ARKStepFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (LSM) SUNLinSolFree(LSM);
    if (A) SUNMatDestroy(A);
    if (MM) SUNMatDestroy(MM);
    if (dky) N_VDestroy(dky);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  bool explicitPart() const { return table.kind != ArkodeTableKind::dirk; }
  bool implicitPart() const { return table.kind != ArkodeTableKind::erk; }
  void updateRoots();
  std::vector<WeightedError> worstComponents() const;
  void forcing(double t, const double* yv, double* F) {
    if (form) form->forcing(t, yv, F);
    else model.rhs(t, yv, F);
  }
};

namespace {

using Impl = ArkodeIntegrator::Impl;

void check(int flag, const char* call) {
  if (flag < 0)
    throw std::runtime_error(std::string("ARKODE setup call ") + call + " failed with flag " + std::to_string(flag));
}

bool allFinite(const double* v, int n) {
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

// As the CVODE trampolines: model exceptions fatal (-1, message kept), a non-finite forcing
// recoverable (+1: ARKODE retries with a smaller step).
int finiteOr(Impl* d, double t, const double* v) {
  if (allFinite(v, d->n)) return 0;
  d->t_nonfinite = t;
  return 1;
}

// Explicit part: all of F (ERK) or its y-independent part F(t, 0) (ImEx).
extern "C" int arkFe(sunrealtype t, N_Vector y, N_Vector f, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "forcing", [&] {
    double* out = N_VGetArrayPointer(f);
    d->forcing(t, d->table.kind == ArkodeTableKind::imex ? d->zero.data() : N_VGetArrayPointer(y), out);
    return finiteOr(d, t, out);
  });
}

// Implicit part: all of F (DIRK) or F(t, y) - F(t, 0) (ImEx).
extern "C" int arkFi(sunrealtype t, N_Vector y, N_Vector f, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "forcing", [&] {
    double* out = N_VGetArrayPointer(f);
    d->forcing(t, N_VGetArrayPointer(y), out);
    if (d->table.kind == ArkodeTableKind::imex) {
      d->forcing(t, d->zero.data(), d->F0.data());
      Eigen::Map<Eigen::VectorXd>(out, d->n) -= d->F0;
    }
    return finiteOr(d, t, out);
  });
}

extern "C" int arkRoots(sunrealtype t, N_Vector y, sunrealtype* g, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "witnesses", [&] {
    d->model.witnesses(t, N_VGetArrayPointer(y), g);
    if (allFinite(g, d->model.numWitnesses())) return 0;
    d->callback_error = "witness function returned a non-finite value";
    return -1;
  });
}

extern "C" int arkMass(sunrealtype t, SUNMatrix Mm, void* ud, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<Impl*>(ud);
  return guardedCallback(d->callback_error, "mass matrix", [&] {
    d->form->massMatrix(t, d->M);
    if (!d->M.allFinite()) {
      d->callback_error = "mass matrix has a non-finite entry";
      return -1;
    }
    Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(Mm), d->n, d->n) = d->M;
    return 0;
  });
}

extern "C" void arkErrHandler(int code, const char* module, const char* function, char* msg, void* ud) {
  auto* d = static_cast<Impl*>(ud);
  const std::string text = std::string(module) + "::" + function + ": " + msg;
  if (code < 0) {
    d->arkode_error = text;
  } else {
    std::fprintf(stderr, "[ARKODE warning] %s\n", text.c_str());
  }
}

std::string flagName(int flag) {
  char* name = ARKStepGetReturnFlagName(flag);
  std::string s = name ? name : std::to_string(flag);
  std::free(name);
  return s;
}

}  // namespace

void Impl::updateRoots() {
  const int nr = model.numWitnesses();
  check(ARKStepRootInit(mem, nr, arkRoots), "ARKStepRootInit");
  if (nr > 0) {
    std::vector<int> dir(nr);
    for (int i = 0; i < nr; ++i) dir[i] = model.witnessDirection(i);
    check(ARKStepSetRootDirection(mem, dir.data()), "ARKStepSetRootDirection");
    check(ARKStepSetNoInactiveRootWarn(mem), "ARKStepSetNoInactiveRootWarn");
  }
}

std::vector<WeightedError> Impl::worstComponents() const {
  N_Vector w = N_VClone(y), e = N_VClone(y);
  std::vector<WeightedError> all;
  if (ARKStepGetErrWeights(mem, w) == ARK_SUCCESS && ARKStepGetEstLocalErrors(mem, e) == ARK_SUCCESS) {
    const auto names = model.stateNames();
    for (int i = 0; i < n; ++i)
      all.push_back({i < static_cast<int>(names.size()) ? names[i] : "y[" + std::to_string(i) + "]",
                     std::abs(NV_Ith_S(w, i) * NV_Ith_S(e, i))});
  }
  N_VDestroy(w);
  N_VDestroy(e);
  const size_t k = std::min<size_t>(5, all.size());
  std::partial_sort(all.begin(), all.begin() + k, all.end(),
                    [](const auto& a, const auto& b) { return a.value > b.value; });
  all.resize(k);
  return all;
}

ArkodeIntegrator::ArkodeIntegrator(HybridOde& model, const ArkodeOptions& opt, double t0, const Eigen::VectorXd& y0) {
  validateOptions(opt, model);
  if (y0.size() != model.size())
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) + " entries, the model has " +
                                std::to_string(model.size()));
  impl_ = std::make_unique<Impl>(model, opt);
  Impl& d = *impl_;
  check(SUNContext_Create(nullptr, &d.ctx), "SUNContext_Create");
  d.y = N_VNew_Serial(d.n, d.ctx);
  d.dky = N_VNew_Serial(d.n, d.ctx);
  useFastSerialOps(d.y);  // before ARKStepCreate: ARKODE's own vectors are clones of y
  useFastSerialOps(d.dky);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n) = y0;
  d.mem = ARKStepCreate(d.explicitPart() ? arkFe : nullptr, d.implicitPart() ? arkFi : nullptr, t0, d.y, d.ctx);
  if (!d.mem) throw std::runtime_error("ARKStepCreate failed");
  check(ARKStepSetUserData(d.mem, &d), "ARKStepSetUserData");
  check(ARKStepSetErrHandlerFn(d.mem, arkErrHandler, &d), "ARKStepSetErrHandlerFn");
  check(ARKStepSetTableNum(d.mem, static_cast<ARKODE_DIRKTableID>(d.table.dirk_id),
                           static_cast<ARKODE_ERKTableID>(d.table.erk_id)),
        "ARKStepSetTableNum");
  if (opt.atol_vec.empty()) {
    check(ARKStepSStolerances(d.mem, opt.rtol, opt.atol), "ARKStepSStolerances");
  } else {
    N_Vector a = N_VClone(d.y);
    std::copy(opt.atol_vec.begin(), opt.atol_vec.end(), N_VGetArrayPointer(a));
    const int flag = ARKStepSVtolerances(d.mem, opt.rtol, a);
    N_VDestroy(a);
    check(flag, "ARKStepSVtolerances");
  }
  // Dense output (grid samples and root finding). With a mass matrix, 6.4.1's Hermite interpolant
  // takes F for y' (measured: 1e-4 errors between steps where the steps are good to 1e-13), so
  // the Lagrange interpolant (solution values only) is used there; also for the vehicle's y' = rhs
  // form (mass_matrix = false), where the Hermite one of degree 5 erred by 4.2e-8 of peak against
  // Lagrange's 1.2e-9 (Verner 8(5,6), rtol 1e-11, tests/solvers/test_arkode_forms.cpp).
  if (model.massMatrixForm()) check(ARKStepSetInterpolantType(d.mem, ARK_INTERP_LAGRANGE), "ARKStepSetInterpolantType");
  check(ARKStepSetInterpolantDegree(d.mem, std::min(ARK_INTERP_MAX_DEGREE, d.table.order)),
        "ARKStepSetInterpolantDegree");
  if (opt.fixed_step > 0) check(ARKStepSetFixedStep(d.mem, opt.fixed_step), "ARKStepSetFixedStep");
  if (opt.h0 > 0) check(ARKStepSetInitStep(d.mem, opt.h0), "ARKStepSetInitStep");
  if (opt.hmin > 0) check(ARKStepSetMinStep(d.mem, opt.hmin), "ARKStepSetMinStep");
  if (opt.hmax > 0) check(ARKStepSetMaxStep(d.mem, opt.hmax), "ARKStepSetMaxStep");
  d.M.resize(d.n, d.n);
  if (d.form) {  // M(t): time-dependent, re-evaluated by ARKODE wherever it needs it
    d.MM = SUNDenseMatrix(d.n, d.n, d.ctx);
    d.LSM = SUNLinSol_Dense(d.y, d.MM, d.ctx);
    if (!d.MM || !d.LSM) throw std::runtime_error("ARKODE: cannot create the mass-matrix solver");
    useFastDenseOps(d.MM, d.LSM);
    check(ARKStepSetMassLinearSolver(d.mem, d.LSM, d.MM, SUNTRUE), "ARKStepSetMassLinearSolver");
    check(ARKStepSetMassFn(d.mem, arkMass), "ARKStepSetMassFn");
  }
  if (d.implicitPart()) {
    d.A = SUNDenseMatrix(d.n, d.n, d.ctx);
    d.LS = SUNLinSol_Dense(d.y, d.A, d.ctx);
    if (!d.A || !d.LS) throw std::runtime_error("ARKODE: cannot create the linear solver");
    useFastDenseOps(d.A, d.LS);
    check(ARKStepSetLinearSolver(d.mem, d.LS, d.A), "ARKStepSetLinearSolver");
  }
  d.updateRoots();
  d.t_start = d.t_last = t0;
  d.clock.restart();
}

ArkodeIntegrator::~ArkodeIntegrator() = default;

void ArkodeIntegrator::reinit(double t, const Eigen::VectorXd& y) {
  Impl& d = *impl_;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n) = y;
  check(ARKStepReInit(d.mem, d.explicitPart() ? arkFe : nullptr, d.implicitPart() ? arkFi : nullptr, t, d.y),
        "ARKStepReInit");
  d.updateRoots();
  d.t_start = d.t_last = t;
  d.clock.restart();
  steps_since_output_ = 0;
}

void ArkodeIntegrator::setStopTime(double tstop) { check(ARKStepSetStopTime(impl_->mem, tstop), "ARKStepSetStopTime"); }

StepReturn ArkodeIntegrator::step(double tout, double& t, Eigen::VectorXd& y) {
  Impl& d = *impl_;
  d.callback_error.clear();
  d.arkode_error.clear();
  const long nst_before = numSteps();
  sunrealtype tret = d.t_last;
  const int flag = ARKStepEvolve(d.mem, tout, d.y, &tret, ARK_ONE_STEP);
  if (flag < 0) {
    std::string detail = d.callback_error;
    if (!d.arkode_error.empty()) detail += (detail.empty() ? "" : "; ") + d.arkode_error;
    throw failure(flagName(flag), detail, currentTime());
  }
  d.t_last = t = tret;
  y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.y), d.n);
  steps_since_output_ += numSteps() - nst_before;
  if (flag == ARK_ROOT_RETURN) return StepReturn::root;
  if (flag == ARK_TSTOP_RETURN) return StepReturn::tstop;
  return StepReturn::step;
}

void ArkodeIntegrator::checkWork() const {
  if (steps_since_output_ > impl_->opt.max_steps)
    throw failure("ARK_TOO_MUCH_WORK",
                  "more than max_steps = " + std::to_string(impl_->opt.max_steps) +
                      " internal steps between output times",
                  currentTime());
}

void ArkodeIntegrator::interpolate(double t, Eigen::VectorXd& y) const {
  const Impl& d = *impl_;
  const int flag = ARKStepGetDky(d.mem, t, 0, d.dky);
  y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(d.dky), d.n);
  if (flag < 0) throw failure(flagName(flag), "ARKStepGetDky outside the last step", t);
}

std::vector<int> ArkodeIntegrator::rootsFound() const {
  std::vector<int> r(impl_->model.numWitnesses(), 0);
  if (!r.empty()) check(ARKStepGetRootInfo(impl_->mem, r.data()), "ARKStepGetRootInfo");
  return r;
}

long ArkodeIntegrator::numSteps() const {
  long nst = 0;
  ARKStepGetNumSteps(impl_->mem, &nst);
  return nst;
}

double ArkodeIntegrator::currentTime() const {
  sunrealtype t = impl_->t_last;
  ARKStepGetCurrentTime(impl_->mem, &t);
  return t;
}

double ArkodeIntegrator::lastStep() const {
  sunrealtype h = 0;
  ARKStepGetLastStep(impl_->mem, &h);
  return h;
}

StatMap ArkodeIntegrator::segmentStats() const {
  const Impl& d = *impl_;
  void* m = d.mem;
  StatMap s;
  auto put = [&](const char* key, int (*get)(void*, long*)) {
    long v = 0;
    get(m, &v);
    s[key] = static_cast<double>(v);
  };
  put("steps", ARKStepGetNumSteps);
  put("step_attempts", ARKStepGetNumStepAttempts);
  put("err_test_fails", ARKStepGetNumErrTestFails);
  put("root_evals", ARKStepGetNumGEvals);
  if (d.form) {
    put("mass_setups", ARKStepGetNumMassSetups);
    put("mass_solves", ARKStepGetNumMassSolves);
  }
  long nfe = 0, nfi = 0;
  ARKStepGetNumRhsEvals(m, &nfe, &nfi);
  s["rhs_evals_explicit"] = static_cast<double>(nfe);
  s["rhs_evals_implicit"] = static_cast<double>(nfi);
  s["rhs_evals"] = static_cast<double>(nfe + nfi);
  if (d.implicitPart()) {
    put("rhs_evals_ls", ARKStepGetNumLinRhsEvals);
    put("jac_evals", ARKStepGetNumJacEvals);
    put("lin_setups", ARKStepGetNumLinSolvSetups);
    put("nonlin_iters", ARKStepGetNumNonlinSolvIters);
    put("nonlin_conv_fails", ARKStepGetNumNonlinSolvConvFails);
  }
  s["last_order"] = d.table.order;
  sunrealtype h = 0, h0 = 0;
  ARKStepGetLastStep(m, &h);
  ARKStepGetActualInitStep(m, &h0);
  s["last_step"] = h;
  s["initial_step"] = h0;
  s["t_start"] = d.t_start;
  s["t_end"] = d.t_last;
  s["wall_time_s"] = d.clock.wallSeconds();
  s["cpu_time_s"] = d.clock.cpuSeconds();
  return s;
}

// As segmentStats: rhs_evals = explicit + implicit; the linear-solver counters only with an
// implicit part (0 otherwise); the order is the table's.
StepCounters ArkodeIntegrator::stepCounters() const {
  const Impl& d = *impl_;
  void* m = d.mem;
  StepCounters c;
  ARKStepGetNumSteps(m, &c.steps);
  long nfe = 0, nfi = 0;
  ARKStepGetNumRhsEvals(m, &nfe, &nfi);
  c.rhs_evals = nfe + nfi;
  ARKStepGetNumErrTestFails(m, &c.err_test_fails);
  if (d.implicitPart()) {
    ARKStepGetNumLinRhsEvals(m, &c.rhs_evals_ls);
    ARKStepGetNumJacEvals(m, &c.jac_evals);
    ARKStepGetNumNonlinSolvConvFails(m, &c.nonlin_conv_fails);
  }
  c.order = d.table.order;
  ARKStepGetLastStep(m, &c.h);
  return c;
}

SolverFailure ArkodeIntegrator::failure(const std::string& flag, const std::string& detail, double t) const {
  std::string d = detail;
  if (impl_->t_nonfinite >= currentTime()) {
    std::ostringstream os;
    os.precision(17);
    os << (d.empty() ? "" : "; ") << "forcing returned non-finite values at t = " << impl_->t_nonfinite
       << " (treated as recoverable: ARKODE cut the step)";
    d += os.str();
  }
  return SolverFailure(flag, t, impl_->worstComponents(), d);
}

HybridResult runHybridArkode(HybridOde& model, const Eigen::VectorXd& y0, const ArkodeOptions& opt,
                             const DriverOptions& drv, Observer* observer) {
  validateOptions(opt, model);
  const StepperFactory make = [&model, &opt](double t0, const Eigen::VectorXd& y) {
    return std::make_unique<ArkodeIntegrator>(model, opt, t0, y);
  };
  return runHybrid(model, y0, make, opt.breakpoints, drv, observer);
}

}  // namespace lvsim
