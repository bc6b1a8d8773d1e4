#pragma once
// Thin RAII wrapper of SUNDIALS KINSOL 6.4.1 for small dense systems F(u) = 0 (trim, equilibria):
// Newton with KINSOL's line search, the caller's analytic Jacobian, scaled unknowns and residuals.
// SUNDIALS types stay in the .cpp (pImpl), as in cvode_integrator.*. Exceptions thrown by the
// callbacks end the solve (KINSOL's unrecoverable error); a non-finite residual is recoverable
// (the line search shortens the step).
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>

namespace lvsim {

struct KinsolOptions {
  double fnormtol = 1e-10;   // stop when max_i |fscale_i F_i| <= fnormtol
  double scsteptol = 1e-14;  // scaled step tolerance (KIN_STEP_LT_STPTOL is reported as a failure)
  long max_iter = 50;        // Newton iterations
  bool line_search = true;   // KIN_LINESEARCH; false: KIN_NONE (full Newton steps)
};

// The system: residual F(u) and its Jacobian dF/du (both may throw).
struct NonlinearSystem {
  int size = 0;
  std::function<void(const Eigen::VectorXd& u, Eigen::VectorXd& F)> residual;
  std::function<void(const Eigen::VectorXd& u, Eigen::MatrixXd& J)> jacobian;
};

struct KinsolResult {
  int flag = 0;                  // KINSol's return value
  std::string flag_name;         // KIN_SUCCESS, KIN_LINESEARCH_NONCONV, ...
  bool converged = false;        // KIN_SUCCESS or KIN_INITIAL_GUESS_OK
  Eigen::VectorXd u;             // the last iterate
  Eigen::VectorXd F;             // F(u)
  double fnorm_initial = 0;      // max_i |fscale_i F_i(u0)|
  double fnorm = 0;              // max_i |fscale_i F_i(u)|
  int worst = -1;                // index of the largest scaled residual at u
  long iterations = 0, residual_evals = 0, jacobian_evals = 0, backtracks = 0;
  std::string detail;            // a callback's exception text or KINSOL's error message
};

class KinsolSolver {
 public:
  // Throws std::invalid_argument on a non-positive size, missing callbacks or bad options.
  KinsolSolver(NonlinearSystem system, const KinsolOptions& options);
  ~KinsolSolver();
  KinsolSolver(const KinsolSolver&) = delete;
  KinsolSolver& operator=(const KinsolSolver&) = delete;

  // One solve from u0 with positive scales (sizes = system size; throws std::invalid_argument
  // otherwise). Never throws on a KINSOL failure: the result carries the flag.
  KinsolResult solve(const Eigen::VectorXd& u0, const Eigen::VectorXd& uscale, const Eigen::VectorXd& fscale);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lvsim
