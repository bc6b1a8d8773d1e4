#pragma once
// The pitch-plane closed-loop vehicle as a hybrid ODE (seed Section 2; equations-notes §3, §5, §6,
// E8, E9, E18, E22, E26): the 9-DOF mechanics, the Option 1/2 control filters, the a2/s integrator
// z_I, the actuator A(s), the gimbal stop (free / held on either stop) and the optional nonlinear
// rigid-body aerodynamics with its 2 deg switch.
//
// State layout y (index: name, unit):
//   0..8    q  = beta [rad], Y [m], phi [rad], eta_1..3 [m], Ys_1..3 [m]
//   9..17   q' = the rates of the same, [rad/s] or [m/s]
//   then, in this order (each section's companion states z_k carry [input unit] s^k):
//   Option 1: F_N (input a0 phi_i + a2 z_I + a1 F_rg r_i, rad), F_rg (input r_i, rad/s), F_a (input
//             y''(x_a), m/s^2);
//   Option 2: F_pg (input phi_i, rad), F_rg (input r_i, rad/s), F_a (input y''(x_a), m/s^2);
//   z_I [rad s] (only with use_integral); actuator A(s) (4 states, input beta_c, rad; only if on).
// stateNames()/stateUnits() list them. Discrete state: mode() = stopSide(gimbal) + 3 * (nonlinear
// aero regime active), so it equals the GimbalMode value whenever the aero is linear.
//
// Not thread-safe: the interpolated coefficients of the last time are cached.
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "lvsim/model/cascade.hpp"
#include "lvsim/model/filters.hpp"
#include "lvsim/model/gain_schedule.hpp"
#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/model/mass_matrix.hpp"
#include "lvsim/model/stop_rule.hpp"
#include "lvsim/model/table.hpp"

namespace lvsim {

// Section 2 coefficients (and optionally the cascade K/C/Q sets) versus flight time. Values are
// flattened at construction so interpolation allocates nothing; outside the knots the end node holds.
class CoefficientTable {
 public:
  // Throws std::invalid_argument on a size mismatch, no node, times not strictly increasing or a
  // non-finite coefficient (naming the field and the node).
  CoefficientTable(std::vector<double> times, std::vector<Section2> nodes, Interp interp = Interp::Linear);

  // The RKG `tables` mode: cascade sets per node (free and locked), interpolated the same way.
  void setCascadeTables(std::vector<CascadeCoefficients> free_sets, std::vector<CascadeCoefficients> locked_sets);
  void computeCascadeTables();  // computeCascade at every node (what the 1967 Data Program did)
  bool hasCascadeTables() const { return !cascade_free_.empty(); }

  // out.t = t. segment (optional, in and out): the table segment of the caller's previous time, a
  // hint for a caller stepping in time (the same values with or without it).
  void evaluate(double t, Section2& out, std::size_t* segment = nullptr) const;
  void evaluateCascade(double t, bool locked, CascadeCoefficients& out,
                       std::size_t* segment = nullptr) const;  // needs the tables
  const std::vector<double>& breakpoints() const { return times_; }
  const std::vector<Section2>& nodes() const { return nodes_; }
  Interp interp() const { return interp_; }

 private:
  struct Flat {  // values(field, node) and spline second derivatives, nodes major (a node's fields contiguous)
    int nfield = 0;
    std::vector<double> v, d2;
  };
  Flat flatten(const std::vector<std::vector<double>>& per_node) const;
  void interpolate(const Flat& f, double t, void* out, std::size_t* segment) const;  // nfield doubles

  std::vector<double> times_;
  std::vector<Section2> nodes_;
  Interp interp_;
  Flat section2_, cascade_free_flat_, cascade_locked_flat_;
  std::vector<CascadeCoefficients> cascade_free_, cascade_locked_;
};

// The cascade's conditioning where it is checked: both gimbal states at every node of a table and
// at every midpoint between two nodes (the nodes come from the Data Program; between them the
// interpolated coefficients can bring A_se closer to singular). The one list of check points: the
// exact RKG path refuses a table with a failed point (ClosedLoopVehicle), the tables path warns at
// the midpoints (io/run_setup.cpp).
struct CascadeCheckPoint {
  double t = 0;
  bool locked = false;    // gimbal held on its stop
  bool midpoint = false;  // between two nodes (else at a node)
  double cond_A_se = 0;   // 2-norm condition number of A_se (meaningless when error is set)
  std::string error;      // computeCascade's std::domain_error message: A_se or Q singular
};
std::vector<CascadeCheckPoint> cascadeConditioning(const CoefficientTable& table);

enum class ControlOption { One = 1, Two = 2 };

struct ControlConfig {
  ControlOption option = ControlOption::One;
  NotchOption notch = NotchOption::A;  // F_N (Option 1 only)
  FilterConstants filters;
  GainSchedule gains{GainScheduleParams{}};
  bool use_integral = false;           // a2/s as the state z_I (E9); a2 from the schedule
  bool option2_printed_form = false;   // E8, Option 2 only: g3 Y' + g4 Y'' instead of g3 Y + g4 Y'
  bool actuator = true;                // false: beta_A = beta_c
};

enum class ImpactLaw { Seed, Momentum };

struct StopConfig {
  bool enabled = true;
  double beta_max = 5.15 * M_PI / 180.0;  // rad
  ImpactLaw impact = ImpactLaw::Seed;
  double release_eps = 0.0;  // release when s beta''_free < -eps (rad/s^2, >= 0)
  StopRule rule = StopRule::held;  // clamp1967: free equations + postStep clamp (model/stop_rule.hpp)
};

// Nonlinear rigid-body aero (E26) at (t, alpha): normal-force coefficient and centre of pressure
// with their alpha-derivatives (for the Jacobian).
struct NonlinearAero {
  double C_N = 0, dC_N = 0;    // 1, 1/rad
  double x_cp = 0, dx_cp = 0;  // m, m/rad
};
using NonlinearAeroFn = std::function<NonlinearAero(double t, double alpha)>;

// C_N(t, alpha) and x_cp(t, alpha) on a grid, bilinear. If the alpha grid starts at >= 0 the table
// is extended by symmetry of the body of revolution: C_N odd, x_cp even in alpha. Ends held.
class AeroTable2D {
 public:
  // C_N, x_cp: rows = times, columns = alphas. Throws std::invalid_argument on bad sizes, a grid
  // not strictly increasing or a non-finite value.
  AeroTable2D(std::vector<double> t, std::vector<double> alpha, Eigen::MatrixXd C_N, Eigen::MatrixXd x_cp);
  NonlinearAero operator()(double t, double alpha) const;

 private:
  std::vector<double> t_, alpha_;
  Eigen::MatrixXd C_N_, x_cp_;
};

struct AeroConfig {
  bool nonlinear = false;
  NonlinearAeroFn table;                      // required when nonlinear
  double alpha_up = 2.0 * M_PI / 180.0;       // linear -> table when |alpha| rises through this
  double alpha_down = 1.9 * M_PI / 180.0;     // table -> linear when |alpha| falls through this
  double v_floor = 1.0;                       // m/s, floor of V in alpha = phi - Y'/V + alpha_w
};

enum class AccelMethod { LU, CascadeExact, CascadeTables };

struct ClosedLoopOptions {
  AccelMethod accel = AccelMethod::LU;
  bool coefficient_breaks = true;  // table knots in breakpoints()
  bool wind_breaks = true;         // alpha_w knots in breakpoints()
};

// Everything the writer wants at (t, y); values() is aligned with outputNames()/outputUnits().
struct Outputs {
  double t = 0;
  Eigen::VectorXd y;
  double alpha = 0, alpha_w = 0, beta_c = 0, beta_A = 0, q_alpha = 0, BM_x = 0, accel = 0;
  double phi_i = 0, r_i = 0, beta_dd_free = 0;
  int gimbal_mode = 0;
  Gains gains{};  // the gains applied at t (B.4 schedule, as the right-hand side sees them)
  Eigen::VectorXd values() const;
};

// Eigenvalues with Re >= -kEigenRoundingTol * max|lambda| are rounding-level zeros in the stiffness
// ratio. The drift (Y, Y_dot: a double zero eigenvalue, a Jordan block of order 2) is split by
// rounding by about sqrt(DBL_EPSILON kappa) max|lambda| (1.0e-8 measured on the reference vehicle at
// liftoff); 1e-6 leaves a factor 100 for the eigenvector conditioning kappa and stays 170 times
// below the slowest physical pole there (1.7e-4 max|lambda|).
inline constexpr double kEigenRoundingTol = 1e-6;

// The stiffness ratio: max |Re| / min |Re| over the eigenvalues with Re < -kEigenRoundingTol
// max|lambda| (0 if there are none). The one definition: ClosedLoopVehicle::linearize, the run
// file's /diagnostics and `lvsim study stiffness` use it.
double stiffnessRatio(const Eigen::VectorXcd& lambda);

struct Linearization {
  Eigen::MatrixXd J;
  Eigen::VectorXd b;                // ydot = J y + b in the current mode at this t
  Eigen::VectorXcd eigenvalues;
  double stiffness_ratio = 0;       // max |Re| / min |Re| over eigenvalues with Re < -kEigenRoundingTol max|lambda|
};

class ClosedLoopVehicle : public HybridOde, public MassMatrixForm {
 public:
  // Throws std::invalid_argument on inconsistent configuration (missing aero table, negative eps,
  // printed Option 2 form without actuator (an algebraic loop), tables mode without cascade tables).
  ClosedLoopVehicle(CoefficientTable coefficients, ControlConfig control, StopConfig stop, AeroConfig aero,
                    Table1D alpha_w, ClosedLoopOptions options = {});

  int size() const override { return n_; }
  void rhs(double t, const double* y, double* ydot) override;
  bool hasJacobian() const override { return true; }
  void jacobian(double t, const double* y, Eigen::MatrixXd& J) override;

  int numWitnesses() const override { return activeWitnesses().n; }
  void witnesses(double t, const double* y, double* g) override;
  int witnessDirection(int i) const override { return activeWitnesses().at(i).direction; }
  std::string witnessName(int i) const override { return activeWitnesses().at(i).name; }
  bool handleWitness(double t, Eigen::VectorXd& y, int i, int direction, EventRecord& ev) override;
  bool checkModeExit(double t, Eigen::VectorXd& y, EventRecord& ev) override;
  bool postStep(double t, Eigen::VectorXd& y) override;

  void beginSegment(double t0) override { segment_t0_ = t0; }
  int mode() const override { return stopSide(gimbal_) + (aero_table_active_ ? 3 : 0); }
  void setMode(int mode) override;
  GimbalMode gimbalMode() const { return gimbal_; }
  bool aeroTableActive() const { return aero_table_active_; }
  const StopConfig& stopConfig() const { return stop_; }
  const AeroConfig& aeroConfig() const { return aero_; }

  std::vector<double> breakpoints(double t0, double t1) const override;
  std::vector<std::string> stateNames() const override;

  // Mass-matrix form (ARKODE): M = I except the mechanical block M_9(t) of assembleMassSystem on
  // the q'' rows and, on the rows of the filters fed by q'' (the accelerometer; the printed
  // Option 2 form), minus their q'' coefficients; F = the same rows without any q'' term.
  MassMatrixForm* massMatrixForm() override { return this; }
  void massMatrix(double t, Eigen::MatrixXd& M) override;
  void forcing(double t, const double* y, double* F) override;
  std::vector<std::string> stateUnits() const;

  // First index of each block in y (-1 if absent).
  struct Layout {
    int q = 0, qd = kDof, pos = -1, rate = -1, accel = -1, z_I = -1, actuator = -1;
    int n_pos = 0, n_rate = 0, n_accel = 0, n_actuator = 0;
  };
  const Layout& layout() const { return lay_; }

  // With ydot (n values): also rhs() at (t, y), from the same evaluation (the run recorder needs both).
  Outputs outputs(double t, const double* y, double* ydot = nullptr);
  std::vector<std::string> outputNames() const;  // aligned with Outputs::values()
  std::vector<std::string> outputUnits() const;

  // Free gimbal acceleration with beta held at the stop of side s (beta' = 0), the release test.
  double freeGimbalAcceleration(double t, const double* y, int s);
  Linearization linearize(double t, const double* y);

 private:
  struct Signals {
    double alpha = 0, alpha_w = 0, beta_c = 0, beta_A = 0, phi_i = 0, r_i = 0, accel = 0, bm = 0;
    Vec9 qdd = Vec9::Zero();
  };
  // The affine part of the evaluation: the real one (wind, stop angle, aero at alpha) or, for the
  // Jacobian, the tangent map (all constants zero, aero replaced by its slopes at the point).
  struct Affine {
    bool tangent = false;
    double alpha_w = 0, beta_max = 0, dAero_Y = 0, dAero_phi = 0;
  };
  // Mass-matrix assembly instead of the solve: q'' is given (not solved for) and the assembled
  // mechanical system is returned.
  struct MassRequest {
    Vec9 qdd = Vec9::Zero();
    MassSystem sys;
  };
  // The witness functions of the current mode as named objects with their direction.
  enum class WitnessKind { StopPos, StopNeg, Release, Aero };
  struct Witness {
    WitnessKind kind;
    const char* name;
    int direction;
  };
  struct WitnessSet {
    std::array<Witness, 3> w;
    int n = 0;
    const Witness& at(int i) const;
  };
  WitnessSet activeWitnesses() const;
  void updateCoefficients(double t);
  const CascadeCoefficients& cascadeSet(bool locked);
  const Eigen::PartialPivLU<Mat9>& massLu(GimbalMode mode);
  void checkCascadeConditioning() const;
  Affine realAffine(double t);
  RigidAero rigidAero(double t, double alpha, const Affine& a) const;
  Vec9 accelerations(const Vec9& q, const Vec9& qd, double beta_A, double alpha, const RigidAero& aero,
                     GimbalMode mode, double beta_max);
  void evaluate(double t, const double* y, GimbalMode mode, const Affine& a, Signals& s, double* ydot,
                MassRequest* mass = nullptr);
  void requireFinite(double t, const double* ydot) const;  // throws std::runtime_error naming the state
  void contact(double t, Eigen::VectorXd& y, int s, EventRecord& ev);
  void release(double t, Eigen::VectorXd& y, EventRecord& ev);
  double absAlpha(double t, const double* y);
  const Gains& gainsAt(double t);
  void stateLabels(std::vector<std::string>& names, std::vector<std::string>& units) const;

  CoefficientTable table_;
  ControlConfig control_;
  StopConfig stop_;
  AeroConfig aero_;
  Table1D alpha_w_;
  ClosedLoopOptions options_;
  LinearBlock pos_, rate_, accel_, actuator_;  // pos_ = F_N (Option 1) or F_pg (Option 2)
  std::vector<int> pos_orders_, rate_orders_, accel_orders_;
  Layout lay_;
  int n_ = 0;
  GimbalMode gimbal_ = GimbalMode::Free;
  double segment_t0_ = std::numeric_limits<double>::infinity();  // no segment: right values
  std::vector<double> gain_breaks_;
  bool aero_table_active_ = false;
  // Cache of the coefficients at cache_t_, and the table segment of the last new time (a hint).
  double cache_t_;
  std::size_t segment_ = 0;
  Section2 c_;
  CascadeCoefficients k_free_, k_locked_;
  bool k_free_ok_ = false, k_locked_ok_ = false;  // the set is that of cache_t_
  Eigen::PartialPivLU<Mat9> lu_free_, lu_held_;     // LU of M at cache_t_ (massLu)
  bool lu_free_ok_ = false, lu_held_ok_ = false;
  // The gains at gains_t_ in the segment that began at gains_t0_ (gainsAt; NaN: none yet).
  double gains_t_ = std::numeric_limits<double>::quiet_NaN(), gains_t0_ = 0;
  Gains gains_{};
  double wind_t_ = std::numeric_limits<double>::quiet_NaN(), wind_ = 0;  // alpha_w at wind_t_ (realAffine)
  Eigen::VectorXd work_;
  // Work vectors sized once (the RHS, Jacobian and mass-matrix paths allocate nothing): jacobian()'s
  // unit vector and column (the column also massMatrix()'s), and y = 0.
  Eigen::VectorXd jac_e_, jac_col_, zero_;
};

// Exact solution of y' = J y + b from y(0) = y0 at time t (augmented matrix exponential).
Eigen::VectorXd affineSolution(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, const Eigen::VectorXd& y0,
                               double t);

}  // namespace lvsim
