#include "lvsim/model/beam.hpp"

#include "lvsim/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Spectra/SymGEigsShiftSolver.h>

#include "lvsim/model/table.hpp"

namespace lvsim {
namespace {

using Vec4 = Eigen::Matrix<double, 4, 1>;

std::string num(double v) { return formatNumber(v, 10); }

// Ritz pairs are accepted at a residual of 1e-15 of the Ritz value: at roundoff, so the modes are
// those of a full eigendecomposition to ~1e-13 (the gaps between the lowest modes are O(1)).
constexpr double kLanczosTol = 1e-15;
constexpr const char* kEigenFailed = "bending: FE beam eigensolver failed (mu or EI out of range?)";

// 4-point Gauss-Legendre on [-1, 1]: exact to degree 7, i.e. mu (linear) times two cubics.
constexpr std::array<double, 4> kGaussX{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                        0.8611363115940526};
constexpr std::array<double, 4> kGaussW{0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                        0.3478548451374538};

// Calls f(x, w) at quadrature points of [a, b], split at every station inside it so that the
// piecewise-linear data are polynomial on each piece.
template <class F>
void integratePieces(double a, double b, const std::vector<double>& stations, F&& f) {
  double lo = a;
  auto it = std::upper_bound(stations.begin(), stations.end(), a);
  while (lo < b) {
    const double hi = (it != stations.end() && *it < b) ? *it++ : b;
    const double c = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
    for (std::size_t q = 0; q < kGaussX.size(); ++q) f(c + r * kGaussX[q], r * kGaussW[q]);
    lo = hi;
  }
}

// Cubic Hermite shape functions on an element of length h, local coordinate s in [0, h]; DOF order
// (w_a, w'_a, w_b, w'_b). Returns the derivative of order d = 0, 1, 2 with respect to x.
Vec4 hermite(double s, double h, int d) {
  const double z = s / h;
  Vec4 N;
  if (d == 0)
    N << 1 - 3 * z * z + 2 * z * z * z, h * (z - 2 * z * z + z * z * z), 3 * z * z - 2 * z * z * z,
        h * (z * z * z - z * z);
  else if (d == 1)
    N << (-6 * z + 6 * z * z) / h, 1 - 4 * z + 3 * z * z, (6 * z - 6 * z * z) / h, 3 * z * z - 2 * z;
  else
    N << (-6 + 12 * z) / (h * h), (-4 + 6 * z) / h, (6 - 12 * z) / (h * h), (-2 + 6 * z) / h;
  return N;
}

// Element e with nodes[e] <= x <= nodes[e + 1]; x must lie in the span.
std::size_t elementOf(const std::vector<double>& nodes, double x) {
  const auto it = std::upper_bound(nodes.begin(), nodes.end(), x);
  const std::size_t e = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - nodes.begin() - 1, 0));
  return std::min(e, nodes.size() - 2);
}

void requirePositive(const std::vector<double>& v, const std::vector<double>& x, const char* name) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]) || v[k] <= 0)
      throw std::invalid_argument(std::string("beam ") + name + " must be finite and > 0: " + name + "[" +
                                  std::to_string(k) + "] = " + num(v[k]) + " at x = " + num(x[k]));
}

// Nodes on [x.front(), x.back()] with a node at every lumped-mass station: a point mass (its
// rotary inertia especially) inside an element puts a kink into the exact solution there and cuts
// the eigenvalue convergence from O(h^4) to O(h). Elements are shared among the segments between
// such stations by repeatedly splitting the segment with the longest elements, so the mesh is
// uniform when no lumped mass lies inside the span.
std::vector<double> meshNodes(const BeamModel& b, int nElements) {
  std::vector<double> breaks{b.x.front(), b.x.back()};
  for (const LumpedMass& p : b.lumped) breaks.push_back(p.x);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  const std::size_t segs = breaks.size() - 1;
  if (static_cast<std::size_t>(nElements) < segs)
    throw std::invalid_argument("beam nElements = " + std::to_string(nElements) + " is fewer than the " +
                                std::to_string(segs) + " segments between lumped-mass stations");
  std::vector<int> count(segs, 1);
  const auto len = [&](std::size_t j) { return breaks[j + 1] - breaks[j]; };
  for (std::size_t k = segs; k < static_cast<std::size_t>(nElements); ++k) {
    std::size_t jmax = 0;
    for (std::size_t j = 1; j < segs; ++j)
      if (len(j) / count[j] > len(jmax) / count[jmax]) jmax = j;
    ++count[jmax];
  }
  std::vector<double> nodes{breaks.front()};
  for (std::size_t j = 0; j < segs; ++j) {
    for (int k = 1; k < count[j]; ++k) nodes.push_back(breaks[j] + len(j) * k / count[j]);
    nodes.push_back(breaks[j + 1]);
  }
  return nodes;
}


// Half-bandwidth of the assembled matrices: 4x4 element blocks on 2 DOFs per node.
constexpr int kBand = 3;

// A symmetric banded matrix by its lower band: band(i, k) = A(i, i - k), k = 0..kBand.
template <class T>
using LowerBand = Eigen::Matrix<T, Eigen::Dynamic, kBand + 1, Eigen::RowMajor>;

LowerBand<double> lowerBand(const Eigen::SparseMatrix<double>& A) {
  LowerBand<double> band = LowerBand<double>::Zero(A.rows(), kBand + 1);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() >= it.col()) band(it.row(), it.row() - it.col()) = it.value();
  return band;
}

// M x for Spectra (the B operator): O(n kBand) on the band.
class BandedSymProduct {
 public:
  using Scalar = double;
  explicit BandedSymProduct(const Eigen::SparseMatrix<double>& M) : m_band(lowerBand(M)) {}
  Eigen::Index rows() const { return m_band.rows(); }
  Eigen::Index cols() const { return m_band.rows(); }
  void perform_op(const double* x, double* y) const {
    const Eigen::Index n = rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      double s = m_band(i, 0) * x[i];
      for (int k = 1; k <= kBand && k <= i; ++k) s += m_band(i, k) * x[i - k];
      for (int k = 1; k <= kBand && i + k < n; ++k) s += m_band(i + k, k) * x[i + k];
      y[i] = s;
    }
  }

 private:
  LowerBand<double> m_band;
};

// (K + sigma M)^-1 x for Spectra. K + sigma M is symmetric positive definite (sigma > 0, M > 0) and
// banded, so its Cholesky factor has no fill outside the band: O(n kBand^2) to factor, O(n kBand)
// per solve. Its condition number grows like (nElements)^4 (about 1e6 for 120 elements); a double
// solve would carry that into the lowest eigenvalues (measured: 1e-10 relative, the dense
// solver's error too), so factor and solve in long double, which makes the operator accurate to
// about eps and the lowest eigenvalues to ~1e-13 (tests/support/dense_modes.hpp).
class BandedShiftInvert {
 public:
  using Scalar = double;
  BandedShiftInvert(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M)
      : m_K(lowerBand(K).cast<long double>()), m_M(lowerBand(M).cast<long double>()), m_x(K.rows()) {}
  Eigen::Index rows() const { return m_K.rows(); }
  Eigen::Index cols() const { return m_K.rows(); }
  // Spectra passes the shift sigma_s of (K - sigma_s M); here sigma_s = -sigma < 0. Factors
  // K - sigma_s M = L L^T in place of the band (L(i, i - k) = m_L(i, k)).
  void set_shift(double sigma_s) {
    m_L = m_K - static_cast<long double>(sigma_s) * m_M;
    const Eigen::Index n = rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int k = kBand; k >= 1; --k) {  // L(i, j), j = i - k, from the row's earlier entries
        if (k > i) continue;
        const Eigen::Index j = i - k;
        long double s = m_L(i, k);
        for (int m = 1; m <= kBand - k && m <= j; ++m) s -= m_L(i, k + m) * m_L(j, m);
        m_L(i, k) = s / m_L(j, 0);
      }
      long double d = m_L(i, 0);
      for (int k = 1; k <= kBand && k <= i; ++k) d -= m_L(i, k) * m_L(i, k);
      if (!(d > 0)) throw std::invalid_argument("bending: K + sigma M is not positive definite (mu or EI out of range?)");
      m_L(i, 0) = std::sqrt(d);
    }
  }
  void perform_op(const double* x, double* y) const {
    const Eigen::Index n = rows();
    for (Eigen::Index i = 0; i < n; ++i) {  // L z = x
      long double s = x[i];
      for (int k = 1; k <= kBand && k <= i; ++k) s -= m_L(i, k) * m_x(i - k);
      m_x(i) = s / m_L(i, 0);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T y = z
      long double s = m_x(i);
      for (int k = 1; k <= kBand && i + k < n; ++k) s -= m_L(i + k, k) * m_x(i + k);
      m_x(i) = s / m_L(i, 0);
      y[i] = static_cast<double>(m_x(i));
    }
  }

 private:
  LowerBand<long double> m_K, m_M, m_L;
  mutable Eigen::Matrix<long double, Eigen::Dynamic, 1> m_x;
};

struct ShiftInvertModes {
  Eigen::VectorXd values;   // lambda, ascending
  Eigen::MatrixXd vectors;  // M-orthonormal, column j for values(j)
};

// The nev eigenpairs of K v = lambda M v nearest -sigma, i.e. the lowest ones (all lambda >= 0):
// Lanczos (Spectra) on the shift-inverted operator, whose spectrum 1 / (lambda + sigma) falls off
// like 1 / k^4 for a beam, so a small Krylov space converges to roundoff in one or two restarts.
// Lanczos needs nev < n; a mesh that small is solved whole, densely. ncv = 12 Krylov vectors for the
// 5 wanted pairs converge to the tolerance in 2 restarts (17 operator applications per node).
ShiftInvertModes allModes(const BeamMatrices& mat, double sigma, int nev) {
  const Eigen::MatrixXd K(mat.K), M(mat.M);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(M, K + sigma * M);
  if (es.info() != Eigen::Success) throw std::invalid_argument(kEigenFailed);
  const Eigen::Index n = K.rows();
  ShiftInvertModes out{Eigen::VectorXd(nev), Eigen::MatrixXd(n, nev)};
  for (Eigen::Index j = 0; j < nev; ++j) {  // nu = 1 / (lambda + sigma) descending = lambda ascending
    out.values(j) = 1.0 / es.eigenvalues()(n - 1 - j) - sigma;
    out.vectors.col(j) = es.eigenvectors().col(n - 1 - j);
  }
  return out;
}

ShiftInvertModes lowestModes(const BeamMatrices& mat, double sigma, int nev) {
  const Eigen::SparseMatrix<double>& K = mat.K;
  const Eigen::SparseMatrix<double>& M = mat.M;
  if (nev >= K.rows()) return allModes(mat, sigma, nev);
  BandedShiftInvert op(K, M);
  BandedSymProduct Bop(M);
  const Eigen::Index n = K.rows(), ncv = std::min<Eigen::Index>(n, std::max(2 * nev, 12));
  Spectra::SymGEigsShiftSolver<BandedShiftInvert, BandedSymProduct, Spectra::GEigsMode::ShiftInvert>
      solver(op, Bop, nev, ncv, -sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, kLanczosTol, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful) throw std::invalid_argument(kEigenFailed);
  return {solver.eigenvalues(), solver.eigenvectors()};
}

}  // namespace

void validateBeamModel(const BeamModel& b) {
  if (b.x.size() < 2)
    throw std::invalid_argument("beam needs at least 2 stations, got " + std::to_string(b.x.size()));
  if (b.mu.size() != b.x.size() || b.EI.size() != b.x.size())
    throw std::invalid_argument("beam x, mu, EI differ in length (" + std::to_string(b.x.size()) + ", " +
                                std::to_string(b.mu.size()) + ", " + std::to_string(b.EI.size()) + ")");
  for (std::size_t k = 0; k < b.x.size(); ++k)
    if (!std::isfinite(b.x[k]))
      throw std::invalid_argument("beam station x[" + std::to_string(k) + "] is not finite");
  const long bad = firstNonIncreasing(b.x);
  if (bad >= 0)
    throw std::invalid_argument("beam stations must be strictly increasing: x[" + std::to_string(bad) +
                                "] = " + num(b.x[bad]) + " after " + num(b.x[bad - 1]));
  requirePositive(b.mu, b.x, "mu");
  requirePositive(b.EI, b.x, "EI");
  for (std::size_t k = 0; k < b.lumped.size(); ++k) {
    const LumpedMass& p = b.lumped[k];
    const std::string id = "beam lumped mass " + std::to_string(k) + " at x = " + num(p.x);
    if (!(p.x >= b.x.front() && p.x <= b.x.back()))
      throw std::invalid_argument(id + " is outside the span [" + num(b.x.front()) + ", " + num(b.x.back()) +
                                  "]");
    if (!std::isfinite(p.m) || p.m <= 0)
      throw std::invalid_argument(id + " has mass " + num(p.m) + " (must be > 0)");
    if (!std::isfinite(p.I) || p.I < 0)
      throw std::invalid_argument(id + " has pitch inertia " + num(p.I) + " (must be >= 0)");
  }
}

RigidProperties rigidProperties(const BeamModel& b) {
  validateBeamModel(b);
  const Table1D mu(b.x, b.mu);
  double m = 0, mx = 0;
  integratePieces(b.x.front(), b.x.back(), b.x, [&](double x, double w) {
    m += w * mu(x);
    mx += w * mu(x) * x;
  });
  for (const LumpedMass& p : b.lumped) {
    m += p.m;
    mx += p.m * p.x;
  }
  RigidProperties r;
  r.m = m;
  r.x_cg = mx / m;
  // Second pass about x_cg: avoids the cancellation of I = sum m x^2 - m x_cg^2.
  integratePieces(b.x.front(), b.x.back(), b.x,
                  [&](double x, double w) { r.I += w * mu(x) * (x - r.x_cg) * (x - r.x_cg); });
  for (const LumpedMass& p : b.lumped) r.I += p.I + p.m * (p.x - r.x_cg) * (p.x - r.x_cg);
  return r;
}

BeamMatrices assembleBeam(const BeamModel& b, int nElements) {
  validateBeamModel(b);
  if (nElements < 1)
    throw std::invalid_argument("beam nElements must be >= 1, got " + std::to_string(nElements));
  const Table1D mu(b.x, b.mu), EI(b.x, b.EI);
  const std::size_t ne = static_cast<std::size_t>(nElements), ndof = 2 * (ne + 1);
  BeamMatrices out;
  out.nodes = meshNodes(b, nElements);
  std::vector<Eigen::Triplet<double>> kt, mt;  // duplicates are summed, in insertion order
  kt.reserve(16 * ne);
  mt.reserve(16 * (ne + b.lumped.size()));
  const auto add = [](std::vector<Eigen::Triplet<double>>& to, std::size_t e, const Eigen::Matrix4d& A) {
    const int o = static_cast<int>(2 * e);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) to.emplace_back(o + r, o + c, A(r, c));
  };
  for (std::size_t e = 0; e < ne; ++e) {
    const double a = out.nodes[e], h = out.nodes[e + 1] - a;
    Eigen::Matrix4d Ke = Eigen::Matrix4d::Zero(), Me = Eigen::Matrix4d::Zero();
    integratePieces(a, out.nodes[e + 1], b.x, [&](double x, double w) {
      const Vec4 N = hermite(x - a, h, 0), B = hermite(x - a, h, 2);
      Me += (w * mu(x)) * N * N.transpose();
      Ke += (w * EI(x)) * B * B.transpose();
    });
    add(mt, e, Me);
    add(kt, e, Ke);
  }
  // A lumped mass adds (m w(x_p)^2 + I w'(x_p)^2) / 2 to the kinetic energy.
  for (const LumpedMass& p : b.lumped) {
    const std::size_t e = elementOf(out.nodes, p.x);
    const double a = out.nodes[e], h = out.nodes[e + 1] - a;
    const Vec4 N = hermite(p.x - a, h, 0), Np = hermite(p.x - a, h, 1);
    add(mt, e, p.m * N * N.transpose() + p.I * Np * Np.transpose());
  }
  const Eigen::Index n = static_cast<Eigen::Index>(ndof);
  out.K.resize(n, n);
  out.M.resize(n, n);
  out.K.setFromTriplets(kt.begin(), kt.end());
  out.M.setFromTriplets(mt.begin(), mt.end());
  return out;
}

BeamModes computeBeamModes(const BeamModel& b, int nModes, int nElements) {
  if (nModes < 1) throw std::invalid_argument("beam nModes must be >= 1, got " + std::to_string(nModes));
  if (nElements < 1 || 2 * (nElements + 1) < nModes + 2)
    throw std::invalid_argument("beam nElements = " + std::to_string(nElements) + " too small for " +
                                std::to_string(nModes) +
                                " elastic modes (need 2 * (nElements + 1) >= nModes + 2)");
  const BeamMatrices mat = assembleBeam(b, nElements);
  const RigidProperties rp = rigidProperties(b);
  const Eigen::Index n = mat.K.rows();
  // K is singular (free-free), and the plain problem K v = lambda M v loses the low end to roundoff
  // of order eps * lambda_max ~ eps * EI / (mu h^4). Shift-invert at -sigma instead,
  // (K + sigma M)^-1 M v = nu v with lambda = 1 / nu - sigma, whose low end is accurate to ~eps * sigma,
  // with sigma of the order of the first elastic eigenvalue (4.73^4 EI / (mu L^4) for a uniform beam).
  const double L = b.x.back() - b.x.front();
  double EIbar = 0;
  for (std::size_t k = 0; k + 1 < b.x.size(); ++k)
    EIbar += 0.5 * (b.EI[k] + b.EI[k + 1]) * (b.x[k + 1] - b.x[k]);
  const double sigma = 500.0 * (EIbar / L) / (rp.m / L * std::pow(L, 4));
  const ShiftInvertModes es = lowestModes(mat, sigma, nModes + 2);
  const auto lambda = [&](Eigen::Index j) { return es.values(j); };
  // What is left is roundoff in K itself: the rigid Rayleigh quotients r^T K r / r^T M r carry about
  // eps * sum_i K_ii / m (deflection DOFs); the allowance is 10x that plus 1e-9 of the first elastic one.
  double sumKww = 0;
  for (Eigen::Index k = 0; k < n; k += 2) sumKww += mat.K.coeff(k, k);
  const double tolRigid = 1e-9 * lambda(2) + 10 * std::numeric_limits<double>::epsilon() * sumKww / rp.m;
  if (std::abs(lambda(0)) > tolRigid || std::abs(lambda(1)) > tolRigid)
    throw std::runtime_error("beam: the two lowest eigenvalues (" + num(lambda(0)) + ", " + num(lambda(1)) +
                             ") are not the rigid-body pair (tolerance " + num(tolRigid) + ")");
  BeamModes out;
  out.omega2_rigid = {lambda(0), lambda(1)};
  out.m = rp.m;
  out.x_cg = rp.x_cg;
  out.I = rp.I;
  out.nodes = mat.nodes;
  out.phi.resize(n, nModes);
  const Eigen::Index nose = n - 2;  // deflection DOF of the last node
  for (int i = 0; i < nModes; ++i) {
    Eigen::VectorXd v = es.vectors.col(i + 2);
    const double vmax = v(Eigen::seq(0, Eigen::last, 2)).cwiseAbs().maxCoeff();
    if (std::abs(v(nose)) < 1e-8 * vmax)
      throw std::runtime_error("beam mode " + std::to_string(i + 1) +
                               " has no nose deflection to normalise by");
    v /= v(nose);
    out.phi.col(i) = v;
    out.T.push_back(v.dot(mat.M * v));
    out.omega_b.push_back(std::sqrt(lambda(i + 2)));
  }
  return out;
}

namespace {
double evalMode(const BeamModes& bm, int i, double x, int d) {
  if (i < 0 || i >= bm.nModes())
    throw std::invalid_argument("beam mode index " + std::to_string(i) + " out of range [0, " +
                                std::to_string(bm.nModes()) + ")");
  if (!(x >= bm.nodes.front() && x <= bm.nodes.back()))
    throw std::invalid_argument("beam station x = " + num(x) + " outside the span [" + num(bm.nodes.front()) +
                                ", " + num(bm.nodes.back()) + "]");
  const std::size_t e = elementOf(bm.nodes, x);
  const double a = bm.nodes[e], h = bm.nodes[e + 1] - a;
  return hermite(x - a, h, d).dot(bm.phi.col(i).segment<4>(static_cast<Eigen::Index>(2 * e)));
}
}  // namespace

double BeamModes::Y(int i, double x) const { return evalMode(*this, i, x, 0); }
double BeamModes::Yp(int i, double x) const { return evalMode(*this, i, x, 1); }

}  // namespace lvsim
