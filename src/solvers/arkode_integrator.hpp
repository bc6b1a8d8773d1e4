#pragma once
// SUNDIALS 6.4.1 ARKODE (ARKStep) over a HybridOde in its mass-matrix form M(t) y' = F(t, y)
// (model/hybrid_system.hpp, MassMatrixForm): the time-dependent mass matrix is handed to ARKODE
// (ARKStepSetMassLinearSolver with time_dep, ARKStepSetMassFn) and solved with the equations, no
// solve inside the right-hand side (mass_matrix = false, or a model without that form: y' = rhs, M = I). Explicit (ERK), diagonally implicit (DIRK) and ImEx tables of
// ARKODE's built-ins by name; root finding, dense output and statistics behind the hybrid driver's
// AdaptiveStepper interface, so outputs, events and run files are those of the CVODE path.
// SUNDIALS types stay in the .cpp (pImpl).
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/solvers/adaptive_stepper.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"

namespace lvsim {

// erk: F explicit. dirk: F implicit (Newton, dense, ARKODE's difference-quotient Jacobian of F:
// with M(t) J(t, y) from the model's analytic Jacobian the implicit runs erred by 1e-5 at rtol
// 1e-12 on the frozen closed-form case, a cause not yet found, so that path is not offered). imex: the
// y-independent part F(t, 0) (wind, stop angle) explicit, F(t, y) - F(t, 0) implicit.
enum class ArkodeTableKind { erk, dirk, imex };

struct ArkodeTable {
  std::string name;  // ARKODE's name, e.g. ARKODE_DORMAND_PRINCE_7_4_5; ImEx pairs ARKODE_ARK548L2SA_8_4_5
  ArkodeTableKind kind;
  int order;           // method order q
  int embedded_order;  // 0: no embedding (fixed steps only)
  int dirk_id, erk_id; // ARKODE table ids (-1: none)
};

// Every built-in table of SUNDIALS 6.4.1 (ERK orders 2-8, DIRK 2-5, the ARK ImEx pairs 3-5).
const std::vector<ArkodeTable>& arkodeTables();
// nullptr if unknown.
const ArkodeTable* findArkodeTable(const std::string& name);
// "NAME, NAME, ..." (error messages, docs).
std::string arkodeTableList();

struct ArkodeOptions {
  std::string table = "ARKODE_DORMAND_PRINCE_7_4_5";
  double rtol = 1e-8;
  double atol = 1e-12;           // scalar absolute tolerance, used when atol_vec is empty
  std::vector<double> atol_vec;  // per-component absolute tolerances
  double fixed_step = 0;         // > 0: fixed steps of this size, no error control (order studies)
  double h0 = 0, hmin = 0, hmax = 0;
  long max_steps = 500;          // internal steps between output times (as CVODE's mxstep)
  BreakpointPolicy breakpoints = BreakpointPolicy::reinit;
  // true: the model's mass-matrix form M(t) y' = F (ARKODE solves M, re-evaluated at every new
  // time: a dense LU per stage time). false: y' = rhs (the model solves M inside its right-hand
  // side, as for CVODE); for an explicit table that is one RHS per stage and no linear algebra in
  // ARKODE. Either way a model with the form gets the Lagrange dense output (arkode_integrator.cpp).
  bool mass_matrix = true;
};

// Throws std::invalid_argument naming the offending option (an unknown table lists the known).
void validateOptions(const ArkodeOptions& opt, HybridOde& model);

class ArkodeIntegrator : public AdaptiveStepper {
 public:
  ArkodeIntegrator(HybridOde& model, const ArkodeOptions& opt, double t0, const Eigen::VectorXd& y0);
  ~ArkodeIntegrator() override;
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;

  void reinit(double t, const Eigen::VectorXd& y) override;
  void setStopTime(double tstop) override;
  StepReturn step(double tout, double& t, Eigen::VectorXd& y) override;
  void checkWork() const override;
  void resetWorkCounter() override { steps_since_output_ = 0; }
  void interpolate(double t, Eigen::VectorXd& y) const override;
  std::vector<int> rootsFound() const override;
  long numSteps() const override;
  double currentTime() const override;
  double lastStep() const override;
  StatMap segmentStats() const override;
  StepCounters stepCounters() const override;
  SolverFailure failure(const std::string& flag, const std::string& detail, double t) const override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  long steps_since_output_ = 0;
};

// The hybrid driver (events, breakpoints, outputs) with ARKODE; as runHybridCvode.
HybridResult runHybridArkode(HybridOde& model, const Eigen::VectorXd& y0, const ArkodeOptions& opt,
                             const DriverOptions& drv, Observer* observer = nullptr);

}  // namespace lvsim
