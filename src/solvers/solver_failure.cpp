#include "lvsim/solvers/solver_failure.hpp"

#include <sstream>

namespace lvsim {

namespace {

std::string failureMessage(const std::string& flag, double t, const std::vector<WeightedError>& worst,
                           const std::string& detail) {
  std::ostringstream os;
  os.precision(17);
  os << "integration failed at t = " << t << " s: " << flag;
  if (!detail.empty()) os << ": " << detail;
  if (!worst.empty()) {
    os.precision(3);
    os << "; largest weighted local errors:";
    for (const auto& w : worst) os << ' ' << w.name << '=' << w.value;
  }
  return os.str();
}

}  // namespace

SolverFailure::SolverFailure(std::string flag, double t, std::vector<WeightedError> worst, std::string detail)
    : std::runtime_error(failureMessage(flag, t, worst, detail)),
      flag_(std::move(flag)),
      t_(t),
      worst_(std::move(worst)),
      detail_(std::move(detail)) {}

}  // namespace lvsim
