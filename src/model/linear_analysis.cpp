#include "lvsim/model/linear_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace lvsim {

namespace {

void checkSizes(const StateSpace& s) {
  const Eigen::Index n = s.A.rows();
  if (n == 0 || s.A.cols() != n || s.B.size() != n || s.C.size() != n)
    throw std::invalid_argument("state space: need A n x n, B and C of n entries, n >= 1 (n = " + std::to_string(n) + ")");
}

// The root of a sign change of g in (lo, hi), by bisection to the resolution of double.
double bisect(const std::function<double(double)>& g, double lo, double hi) {
  double glo = g(lo);
  for (int k = 0; k < 200 && hi - lo > 4e-16 * hi; ++k) {
    const double mid = 0.5 * (lo + hi), gm = g(mid);
    if ((gm < 0) == (glo < 0)) lo = mid, glo = gm;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double phaseMarginDeg(std::complex<double> L) {
  double pm = 180.0 + std::arg(L) * 180.0 / M_PI;  // arg in (-180, 180] -> pm in (0, 360]
  if (pm > 180.0) pm -= 360.0;
  return pm;
}

double gainMarginDb(std::complex<double> L) { return -20.0 * std::log10(std::abs(L)); }

}  // namespace

std::complex<double> loopResponse(const StateSpace& s, double w) {
  checkSizes(s);
  Eigen::MatrixXcd M = -s.A.cast<std::complex<double>>();
  M.diagonal().array() += std::complex<double>(0, w);
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const Eigen::VectorXcd x = lu.solve(s.B.cast<std::complex<double>>());
  if (!x.allFinite() || std::abs(lu.determinant()) == 0)
    throw std::domain_error("loop response: j w = " + std::to_string(w) + " rad/s is a pole of the open loop");
  return (s.C.cast<std::complex<double>>() * x).value() + s.D;
}

std::vector<double> frequencyGrid(double w_min, double w_max, int per_decade, const std::vector<double>& modal_w,
                                  double rel, int dense) {
  if (!(w_min > 0) || !(w_max > w_min) || per_decade < 1 || !std::isfinite(w_max))
    throw std::invalid_argument("frequency grid: need 0 < w_min < w_max and >= 1 point per decade (empty grid)");
  std::vector<double> g;
  const double decades = std::log10(w_max / w_min);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * per_decade)) + 1);
  for (int k = 0; k < n; ++k) g.push_back(w_min * std::pow(10.0, decades * k / (n - 1)));
  for (double wm : modal_w)
    for (int k = 0; k < dense && wm > w_min && wm < w_max; ++k) {
      const double w = wm * (1 - rel + 2 * rel * k / std::max(dense - 1, 1));
      if (w > w_min && w < w_max) g.push_back(w);
    }
  std::sort(g.begin(), g.end());
  g.erase(std::unique(g.begin(), g.end()), g.end());
  return g;
}

std::vector<Crossing> stabilityMargins(const StateSpace& s, const std::vector<double>& grid) {
  if (grid.size() < 2) throw std::invalid_argument("stability margins: the frequency grid has fewer than 2 points");
  auto L = [&](double w) { return loopResponse(s, w); };
  auto logGain = [&](double w) { return std::log(std::abs(L(w))); };
  auto imag = [&](double w) { return L(w).imag(); };
  std::vector<Crossing> out;
  if (grid.front() == 0) {
    const std::complex<double> L0 = L(0);
    if (L0.real() < 0) out.push_back({CrossingKind::Phase, 0.0, gainMarginDb(L0)});
  }
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) {
    const double a = std::max(grid[k], 1e-300), b = grid[k + 1];
    const std::complex<double> La = L(a), Lb = L(b);
    if ((std::abs(La) < 1) != (std::abs(Lb) < 1)) {
      const double w = bisect(logGain, a, b);
      out.push_back({CrossingKind::Gain, w, phaseMarginDeg(L(w))});
    }
    if ((La.imag() < 0) != (Lb.imag() < 0)) {
      const double w = bisect(imag, a, b);
      const std::complex<double> Lw = L(w);
      if (Lw.real() < 0) out.push_back({CrossingKind::Phase, w, gainMarginDb(Lw)});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Crossing& x, const Crossing& y) { return x.w < y.w; });
  return out;
}

EigenDecomposition eigenDecompose(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  EigenDecomposition d;
  d.lambda = es.eigenvalues();
  d.V = es.eigenvectors();
  d.W = d.V.partialPivLu().solve(Eigen::MatrixXcd::Identity(A.rows(), A.cols()));  // rows: left vectors
  d.participation.resize(A.rows(), A.cols());
  for (Eigen::Index k = 0; k < A.rows(); ++k)
    for (Eigen::Index i = 0; i < A.rows(); ++i) d.participation(i, k) = std::abs(d.W(k, i) * d.V(i, k));
  return d;
}

std::vector<Eigenmode> modesOf(const EigenDecomposition& d, const std::vector<int>& group_of_state, int n_groups) {
  const Eigen::Index n = d.lambda.size();
  if (static_cast<std::size_t>(n) != group_of_state.size())
    throw std::invalid_argument("identify modes: the state groups do not match the matrix");
  std::vector<Eigenmode> out;
  for (Eigen::Index k = 0; k < n; ++k) {
    std::vector<double> part(static_cast<std::size_t>(n_groups), 0.0);
    for (Eigen::Index i = 0; i < n; ++i) part.at(static_cast<std::size_t>(group_of_state[i])) += d.participation(i, k);
    const auto top = std::max_element(part.begin(), part.end());
    const double total = std::accumulate(part.begin(), part.end(), 0.0);
    out.push_back({d.lambda(k), static_cast<int>(top - part.begin()), total > 0 ? *top / total : 0.0});
  }
  return out;
}

std::vector<Eigenmode> identifyModes(const Eigen::MatrixXd& A, const std::vector<int>& group_of_state, int n_groups) {
  if (A.rows() != A.cols() || static_cast<std::size_t>(A.rows()) != group_of_state.size())
    throw std::invalid_argument("identify modes: the state groups do not match the matrix");
  std::vector<Eigenmode> out = modesOf(eigenDecompose(A), group_of_state, n_groups);
  std::sort(out.begin(), out.end(), [](const Eigenmode& a, const Eigenmode& b) {
    if (a.group != b.group) return a.group < b.group;
    if (a.omega() != b.omega()) return a.omega() < b.omega();
    return a.lambda.imag() > b.lambda.imag();
  });
  return out;
}

}  // namespace lvsim
