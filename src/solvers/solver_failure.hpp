#pragma once
// The one failure type of every integrator (CVODE, ARKODE, RKG) and of the shared event core:
// a flag, the time reached, the worst components and a detail. Integrators throw it internally;
// the drivers return it in HybridResult (never thrown to the caller).
#include <stdexcept>
#include <string>
#include <vector>

namespace lvsim {

struct WeightedError {
  std::string name;  // state name from HybridOde::stateNames()
  double value;      // |error weight * estimated local error|; > 1 fails the error test
};

// Any integration failure: the SUNDIALS flag name (CV_CONV_FAILURE, ARK_ERR_FAILURE ...) or a
// driver flag ("chattering", "CV_TOO_MUCH_WORK" from max_steps, "non_finite_state" from RKG), the
// time reached, the components with the largest weighted local error (Cantera getErrorInfo; for
// RKG the non-finite components), and a detail (the model's exception message if it threw).
class SolverFailure : public std::runtime_error {
 public:
  SolverFailure(std::string flag, double t, std::vector<WeightedError> worst, std::string detail);
  const std::string& flag() const { return flag_; }
  double t() const { return t_; }
  const std::vector<WeightedError>& worst() const { return worst_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string flag_;
  double t_;
  std::vector<WeightedError> worst_;
  std::string detail_;
};

}  // namespace lvsim
