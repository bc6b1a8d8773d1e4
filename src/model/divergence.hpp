#pragma once
// Divergence of an accepted state: a non-finite component, or one beyond a bound no physical
// flight reaches (default 1e6 in the state's SI unit: rad, m, rad/s, m/s; the reference flight's
// largest state is below 1e3). Integrators only see their own error estimates: a fixed-step run
// in RKG `tables` mode can grow to phi = 1e11 rad with every step "accepted". Both integrators'
// samples go through checkDivergence, so such a run ends `failed`, with the worst components.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/model/format.hpp"

namespace lvsim {

constexpr double kDefaultStateBound = 1e6;

class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(double t, std::vector<std::pair<std::string, double>> worst, const std::string& what)
      : std::runtime_error(what), t_(t), worst_(std::move(worst)) {}
  double t() const { return t_; }
  // The offending components, largest |value| first (non-finite ones first of all), at most 3.
  const std::vector<std::pair<std::string, double>>& worst() const { return worst_; }

 private:
  double t_;
  std::vector<std::pair<std::string, double>> worst_;
};

// Throws DivergenceError if y at time t has a component that is not finite or exceeds `bound`
// in magnitude; names[i] labels y(i).
inline void checkDivergence(double t, const Eigen::VectorXd& y, const std::vector<std::string>& names,
                            double bound) {
  auto badness = [](double v) { return std::isfinite(v) ? std::abs(v) : HUGE_VAL; };
  std::vector<std::pair<std::string, double>> bad;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (!(std::abs(y(i)) <= bound))
      bad.emplace_back(static_cast<std::size_t>(i) < names.size() ? names[i] : "y" + std::to_string(i), y(i));
  if (bad.empty()) return;
  std::stable_sort(bad.begin(), bad.end(), [&](const auto& a, const auto& b) { return badness(a.second) > badness(b.second); });
  if (bad.size() > 3) bad.resize(3);
  std::string list;
  for (const auto& [n, v] : bad) list += (list.empty() ? "" : ", ") + n + " = " + formatNumber(v, 6);
  throw DivergenceError(t, bad, "state diverged at t = " + formatNumber(t, 10) + " s: " + list +
                                    " (bound " + formatNumber(bound, 6) + ", solver.state_bound)");
}

}  // namespace lvsim
