#pragma once
// The interface between a model and the integrators: a smooth ODE per mode, mode-dependent
// witness (root) functions with their resets, and known time discontinuities (Drake's witness
// functions, Cantera's FuncEval). Models implement it; src/solvers/ drives it.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace lvsim {

// One discrete event: what happened, when, and the state just before and after.
struct EventRecord {
  double t = 0;
  std::string kind;          // e.g. "stick_pos", "graze", "release", "aero_switch", "breakpoint"
  int witness = -1;          // index of the witness function that fired (-1: none, e.g. a time event)
  std::string witness_name;  // its name (HybridOde::witnessName; empty: none)
  int direction = 0;         // sign of the crossing (+1 rising, -1 falling)
  int mode_before = 0, mode_after = 0;
  Eigen::VectorXd y_before, y_after;
  double detail = 0;         // kind-specific value (e.g. the free gimbal acceleration at contact)
};

class MassMatrixForm;

class HybridOde {
 public:
  virtual ~HybridOde() = default;

  virtual int size() const = 0;
  // Right-hand side of the current mode; smooth in t and y within the mode (never tests a
  // switching condition). Throws on non-finite results.
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  // Analytic Jacobian d(ydot)/dy of the current mode, if the model has one.
  virtual bool hasJacobian() const { return false; }
  virtual void jacobian(double /*t*/, const double* /*y*/, Eigen::MatrixXd& /*J*/) {}
  // Structural nonzeros of the Jacobian, valid in every mode (true: may be nonzero). A sparse
  // linear solver (KLU) builds its fixed pattern from it, plus the diagonal. Default: dense.
  virtual Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> jacobianPattern() const {
    return Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(size(), size(), true);
  }

  // Witness functions of the current mode (their number may change with the mode). Inactive
  // entries must never sit at zero; directions: +1 rising only, -1 falling only, 0 both.
  virtual int numWitnesses() const { return 0; }
  virtual void witnesses(double /*t*/, const double* /*y*/, double* /*g*/) {}
  virtual int witnessDirection(int /*i*/) const { return 0; }
  // Name of witness i of the current mode (event records, failure reports).
  virtual std::string witnessName(int i) const { return "g" + std::to_string(i); }
  // Applies the reset and mode switch of witness i located at t (y is updated in place). Returns
  // false if the crossing causes no event (the integrator then just continues).
  virtual bool handleWitness(double /*t*/, Eigen::VectorXd& /*y*/, int /*i*/, int /*direction*/,
                             EventRecord& /*ev*/) {
    return false;
  }
  // Immediately after a switch: does the new mode's exit condition already hold at t? If so,
  // switch again (y updated) and return true. Called repeatedly until false (bounded by caller).
  virtual bool checkModeExit(double /*t*/, Eigen::VectorXd& /*y*/, EventRecord& /*ev*/) { return false; }
  // Called by the fixed-step RKG path after every step under its `clamp1967` rule only: the
  // model's literal 1967 clamp (|beta| > beta_max -> beta = s beta_max, beta' = 0). Returns true
  // if y was changed. No other integrator calls it.
  virtual bool postStep(double /*t*/, Eigen::VectorXd& /*y*/) { return false; }

  // A new integration segment starts at t0 (at the start, after an event or a breakpoint). Until
  // the next segment the model extends each time discontinuity smoothly from the left: an RHS
  // evaluated exactly at a breakpoint that ends the segment uses the old piece.
  virtual void beginSegment(double /*t0*/) {}

  virtual int mode() const { return 0; }
  virtual void setMode(int /*mode*/) {}

  // Known discontinuities in time (gain switches, table knots) within (t0, t1], sorted.
  virtual std::vector<double> breakpoints(double /*t0*/, double /*t1*/) const { return {}; }

  // Names and units of the state components (for failure reports and output files).
  virtual std::vector<std::string> stateNames() const = 0;

  // The same equations as a mass-matrix system (below), if the model can assemble one.
  virtual MassMatrixForm* massMatrixForm() { return nullptr; }
};

// The current mode's equations assembled as M(t) y' = F(t, y), the form ARKODE solves natively
// (no solve inside the right-hand side). M depends on t and the mode only, never on y; in exact
// arithmetic M(t) rhs(t, y) = F(t, y). Same smoothness and breakpoint rules as HybridOde::rhs.
class MassMatrixForm {
 public:
  virtual ~MassMatrixForm() = default;
  virtual void massMatrix(double t, Eigen::MatrixXd& M) = 0;         // n x n
  virtual void forcing(double t, const double* y, double* F) = 0;    // n entries
};

}  // namespace lvsim
