#include "lvsim/model/data_program.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>

#include "lvsim/model/beam.hpp"
#include "lvsim/model/slosh.hpp"

namespace lvsim {

namespace {

// 5-point Gauss-Legendre on [-1, 1]: exact to degree 9 (a linear load times two cubic shapes is 7).
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};

std::string at(double t) { return "t = " + std::to_string(t) + " s"; }

// Piecewise-linear value of (x, y) at s; zero outside [x.front(), x.back()].
double linearOnGrid(const std::vector<double>& x, const std::vector<double>& y, double s) {
  if (s < x.front() || s > x.back()) return 0.0;
  auto it = std::upper_bound(x.begin(), x.end(), s);
  const std::size_t i = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - x.begin() - 1, 0), x.size() - 2);
  const double w = (s - x[i]) / (x[i + 1] - x[i]);
  return y[i] + w * (y[i + 1] - y[i]);
}

// Integral over [a, b] of g, split at the sorted breakpoints so that g is polynomial per piece.
template <class G>
double integrate(double a, double b, std::vector<double> breaks, G&& g) {
  breaks.push_back(a);
  breaks.push_back(b);
  std::sort(breaks.begin(), breaks.end());
  double sum = 0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = std::max(a, breaks[k]), hi = std::min(b, breaks[k + 1]);
    if (!(hi > lo)) continue;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (int n = 0; n < 5; ++n) sum += kGaussW[n] * half * g(mid + half * kGaussX[n]);
  }
  return sum;
}

ModeShapeSet directModes(const BendingSpec& b, double t) {
  const auto& nodes = b.nodes;
  ModeShapeSet m;
  m.x = b.stations;
  auto hi = std::upper_bound(nodes.begin(), nodes.end(), t, [](double s, const ModeSetNode& n) { return s < n.t; });
  const std::size_t j = hi == nodes.end() ? nodes.size() - 1 : static_cast<std::size_t>(hi - nodes.begin());
  const std::size_t i = j == 0 ? 0 : j - 1;
  // Linear in time between the bracketing nodes, the end nodes held outside them.
  const double w = j == i ? 0.0 : std::clamp((t - nodes[i].t) / (nodes[j].t - nodes[i].t), 0.0, 1.0);
  const ModeSetNode &a = nodes[i], &c = nodes[j];
  m.omega_b = (1 - w) * a.omega_b + w * c.omega_b;
  m.zeta_b = (1 - w) * a.zeta_b + w * c.zeta_b;
  m.T = (1 - w) * a.T + w * c.T;
  for (int k = 0; k < 3; ++k) {
    m.Y[k].resize(m.x.size());
    m.Yp[k].resize(m.x.size());
    for (std::size_t s = 0; s < m.x.size(); ++s) {
      m.Y[k][s] = (1 - w) * a.Y[k][s] + w * c.Y[k][s];
      m.Yp[k][s] = (1 - w) * a.Yp[k][s] + w * c.Yp[k][s];
    }
  }
  return m;
}

// Each liquid surface is a step in mu, represented by a linear ramp over kStep metres (the beam
// model takes piecewise-linear distributions).
constexpr double kStep = 1e-4;

}  // namespace

BeamModel beamModelAt(const VehicleDescription& v, double t) {
  const BendingSpec& b = v.bending;
  std::vector<double> xs = b.mu_dry.x;
  struct Column { double lo, hi, mu; };
  std::vector<Column> cols;
  for (const Tank& tank : v.tanks) {
    const double h = tank.liquidHeight(t);
    if (h <= 0) continue;
    cols.push_back({tank.bottom, tank.bottom + h, tank.density * M_PI * tank.radius * tank.radius});
    for (double e : {tank.bottom, tank.bottom + h}) {
      xs.push_back(e - kStep);
      xs.push_back(e + kStep);
    }
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::remove_if(xs.begin(), xs.end(), [&](double x) { return x < b.mu_dry.x.front() || x > b.mu_dry.x.back(); }),
           xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double c) { return c - a < 1e-9; }), xs.end());
  BeamModel m;
  m.x = xs;
  for (double x : xs) {
    double mu = linearOnGrid(b.mu_dry.x, b.mu_dry.value, x);
    for (const Column& c : cols)
      if (x > c.lo && x < c.hi) mu += c.mu;
    m.mu.push_back(mu);
    m.EI.push_back(linearOnGrid(b.EI.x, b.EI.value, x));
  }
  for (const LumpedMassSpec& l : b.lumped) m.lumped.push_back({l.x, l.mass, l.inertia});
  return m;
}

namespace {

ModeShapeSet beamModes(const VehicleDescription& v, const BeamModel& model) {
  const BeamModes bm = computeBeamModes(model, 3, v.bending.elements);
  ModeShapeSet m;
  m.x = bm.nodes;
  for (int i = 0; i < 3; ++i) {
    m.omega_b(i) = bm.omega_b[i];
    m.T(i) = bm.T[i];
    for (double x : m.x) {
      m.Y[i].push_back(bm.Y(i, x));
      m.Yp[i].push_back(bm.Yp(i, x));
    }
  }
  m.zeta_b = v.bending.zeta_b;
  return m;
}

void fillModeValues(const ModeShapeSet& m, PhysicalPoint& p) {
  p.omega_b = m.omega_b;
  p.zeta_b = m.zeta_b;
  p.T = m.T;
  for (int i = 0; i < 3; ++i) {
    p.Y_E(i) = m.value(i, p.x_E), p.Yp_E(i) = m.slope(i, p.x_E);
    p.Y_a(i) = m.value(i, p.x_a), p.Yp_a(i) = m.slope(i, p.x_a);
    p.Yp_G(i) = m.slope(i, p.x_G), p.Yp_RG(i) = m.slope(i, p.x_RG);
    for (int j = 0; j < 3; ++j) p.Y_s(i, j) = m.value(i, p.x_s(j)), p.Yp_s(i, j) = m.slope(i, p.x_s(j));
  }
}

void fillSlosh(const VehicleDescription& v, double t, PhysicalPoint& p) {
  const double a = (p.F - p.D) / p.m;
  for (int j = 0; j < 3; ++j) {
    const SloshSpec& s = v.slosh[j];
    p.zeta_s(j) = s.zeta_s(t);
    if (s.model == SloshSpec::Model::Direct) {
      p.m_s(j) = s.m_s(t), p.x_s(j) = s.x_s(t), p.omega_s(j) = s.omega_s(t);
      continue;
    }
    const Tank& tank = v.tanks[static_cast<std::size_t>(s.tank)];
    if (!(a > 0)) throw std::domain_error("slosh " + s.name + ": axial acceleration (F-D)/m is not positive at " + at(t));
    const SloshParameters sp = sloshModelFromMass({tank.radius, tank.length, tank.bottom, tank.density}, tank.liquid_mass(t), a);
    p.m_s(j) = sp.m_1, p.x_s(j) = sp.x_s, p.omega_s(j) = sp.omega_1;
  }
}

// Force summation forward of the station x_b (equations-notes E24): the forward section's lateral
// load (aero minus inertia of the quasi-static rigid response to alpha, beta; inertia of the modes).
void computedBendingMoment(const VehicleDescription& v, const BeamModel& model, const ModeShapeSet& modes,
                           const std::vector<double>& aero_x, const std::vector<double>& aero_dCNdx, PhysicalPoint& p) {
  const double xb = p.x_bm, xn = model.x.back(), qS = p.q * p.S_A;
  const double A_t = qS * p.C_Nalpha / p.m, A_r = qS * p.C_Nalpha * (p.x_cg - p.x_cp) / p.I;
  const double B_t = p.F_c / p.m, B_r = p.F_c * (p.x_cg - p.x_E) / p.I;
  std::vector<double> breaks = model.x;
  breaks.insert(breaks.end(), modes.x.begin(), modes.x.end());
  auto mu = [&](double x) { return linearOnGrid(model.x, model.mu, x); };
  double Ma = 0, Mb = 0;
  Vec3 Me = Vec3::Zero();
  Ma -= integrate(xb, xn, breaks, [&](double x) { return (x - xb) * mu(x) * (A_t - (x - p.x_cg) * A_r); });
  Mb -= integrate(xb, xn, breaks, [&](double x) { return (x - xb) * mu(x) * (B_t - (x - p.x_cg) * B_r); });
  for (int i = 0; i < 3; ++i)
    Me(i) -= integrate(xb, xn, breaks, [&](double x) { return (x - xb) * mu(x) * modes.value(i, x); });
  for (const LumpedMassSpec& l : v.bending.lumped) {
    if (l.x <= xb) continue;
    Ma -= (l.x - xb) * l.mass * (A_t - (l.x - p.x_cg) * A_r) - l.inertia * A_r;
    Mb -= (l.x - xb) * l.mass * (B_t - (l.x - p.x_cg) * B_r) - l.inertia * B_r;
    for (int i = 0; i < 3; ++i) Me(i) -= (l.x - xb) * l.mass * modes.value(i, l.x) + l.inertia * modes.slope(i, l.x);
  }
  if (aero_x.empty()) {
    if (p.x_cp > xb) Ma += (p.x_cp - xb) * qS * p.C_Nalpha;
  } else {
    Ma += qS * integrate(xb, xn, aero_x, [&](double x) { return (x - xb) * linearOnGrid(aero_x, aero_dCNdx, x); });
  }
  p.Mp_alpha = Ma, p.Mp_beta = Mb, p.Mp_eta = Me;
}

std::vector<double> distributionAt(const AeroSpec& a, double t) {
  const auto& T = a.dist_t;
  std::vector<double> row(a.dist_x.size());
  if (t <= T.front()) return a.dCNdx.front();
  if (t >= T.back()) return a.dCNdx.back();
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  const double w = (t - T[j - 1]) / (T[j] - T[j - 1]);
  for (std::size_t k = 0; k < row.size(); ++k) row[k] = (1 - w) * a.dCNdx[j - 1][k] + w * a.dCNdx[j][k];
  return row;
}

void collectPlaceholders(const VehicleDescription& v, std::vector<std::string>& out) {
  auto add = [&](const std::string& name, const Provenance& p) {
    if (p.placeholder()) out.push_back(name + " [" + p.grade + "] " + p.source);
  };
  const std::pair<const char*, const TimeTable*> tables[] = {
      {"F", &v.F}, {"F_c", &v.F_c}, {"D", &v.D}, {"m", &v.m}, {"I", &v.I}, {"x_cg", &v.x_cg}, {"q", &v.q},
      {"V", &v.V}, {"mach", &v.mach}, {"altitude", &v.altitude}, {"chi_c", &v.chi_c}};
  for (const auto& [n, tt] : tables) add(n, tt->provenance);
  add("engines", v.engines.provenance);
  for (const Tank& t : v.tanks) add("tanks." + t.name + ".liquid_mass", t.liquid_mass.provenance);
  for (const SloshSpec& s : v.slosh) {
    add("slosh." + s.name + ".zeta_s", s.zeta_s.provenance);
    if (s.model == SloshSpec::Model::Direct) {
      add("slosh." + s.name + ".m_s", s.m_s.provenance);
      add("slosh." + s.name + ".x_s", s.x_s.provenance);
      add("slosh." + s.name + ".omega_s", s.omega_s.provenance);
    }
  }
  add("bending", v.bending.provenance);
  add("aero", v.aero.provenance);
  if (v.aero.model == AeroSpec::Model::Point) {
    add("aero.C_Nalpha", v.aero.C_Nalpha.provenance);
    add("aero.x_cp", v.aero.x_cp.provenance);
  }
}

NodeDiagnostics diagnose(const Section2& c, Variant variant, const CascadeCoefficients& f,
                         const CascadeCoefficients& l) {
  NodeDiagnostics d;
  const MassSystem s = assembleMassSystem(c, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, GimbalMode::Free, 0.1);
  Mat9 S = scaledMassMatrix(c, s.M);
  for (int j = 0; j < kTanks; ++j)  // an empty tank's row carries no mass (notes §3)
    if (c.m_s(j) == 0) S.row(kYs + j) = s.M.row(kYs + j), S.col(kYs + j).setZero(), S(kYs + j, kYs + j) = 1;
  d.asymmetry = (S - S.transpose()).cwiseAbs().maxCoeff() / S.cwiseAbs().maxCoeff();
  d.cholesky_ok = Eigen::LLT<Mat9>(0.5 * (S + S.transpose())).info() == Eigen::Success;
  d.det_M = s.M.determinant();
  const auto sv = Eigen::JacobiSVD<Mat9>(s.M).singularValues();
  d.cond_M = sv(0) / sv(kDof - 1);
  d.cond_A_se_free = f.cond_A_se;
  d.cond_A_se_locked = l.cond_A_se;
  if (!(d.det_M > 0)) throw std::domain_error("mass matrix M is singular or not positive (det M = " + std::to_string(d.det_M) + ") at " + at(c.t));
  if (variant == Variant::Resolved && (d.asymmetry > 1e-12 || !d.cholesky_ok))
    throw std::domain_error("D*M is not the symmetric positive-definite kinetic-energy matrix (asymmetry " +
                            std::to_string(d.asymmetry) + ") at " + at(c.t) + ": inconsistent mass data");
  return d;
}

// An input far outside its physical range can overflow a product to inf (then NaN): stop here,
// naming the coefficient and the node, rather than hand it to the cascade, a run or a listing.
const char* const kOutOfRange = ": an input is outside its physical range";

void requireFinite(const Section2& c) {
  visitSection2([&](const FieldInfo& fi, double v) {
    if (!std::isfinite(v))
      throw std::domain_error(std::string("non-finite coefficient ") + fi.name +
                              (fi.i ? "(" + std::to_string(fi.i) + (fi.k ? "," + std::to_string(fi.k) : "") + ")" : "") +
                              " at " + at(c.t) + kOutOfRange);
  }, c);
}

void requireFinite(const CascadeCoefficients& k, bool locked, double t) {
  for (std::size_t i = 0; i < k.K.size(); ++i)
    if (!std::isfinite(k.K[i]))
      throw std::domain_error("non-finite cascade coefficient K" + std::to_string(i) + " (gimbal " +
                              (locked ? "held" : "free") + ") at " + at(t) + kOutOfRange);
}

}  // namespace

double Tank::liquidHeight(double t) const { return liquid_mass(t) / (density * M_PI * radius * radius); }

double ModeShapeSet::value(int i, double s) const {
  const auto& Yi = Y[i];
  const auto& Di = Yp[i];
  if (s <= x.front()) return Yi.front() + Di.front() * (s - x.front());
  if (s >= x.back()) return Yi.back() + Di.back() * (s - x.back());
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), s) - x.begin()) - 1, x.size() - 2);
  const double h = x[k + 1] - x[k], u = (s - x[k]) / h;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u), h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  return h00 * Yi[k] + h10 * h * Di[k] + h01 * Yi[k + 1] + h11 * h * Di[k + 1];
}

double ModeShapeSet::slope(int i, double s) const {
  const auto& Yi = Y[i];
  const auto& Di = Yp[i];
  if (s <= x.front()) return Di.front();
  if (s >= x.back()) return Di.back();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), s) - x.begin()) - 1, x.size() - 2);
  const double h = x[k + 1] - x[k], u = (s - x[k]) / h;
  const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1, d01 = -6 * u * u + 6 * u, d11 = 3 * u * u - 2 * u;
  return (d00 * Yi[k] + d01 * Yi[k + 1]) / h + d10 * Di[k] + d11 * Di[k + 1];
}

void aeroIntegrals(const std::vector<double>& x, const std::vector<double>& dCNdx, double x_cg,
                   const ModeShapeSet& modes, PhysicalPoint& p) {
  std::vector<double> breaks = modes.x;
  const double a = x.front(), b = x.back();
  auto load = [&](double s) { return linearOnGrid(x, dCNdx, s); };
  for (int i = 0; i < 3; ++i) {
    p.C_Nbl(i) = integrate(a, b, breaks, [&](double s) { return load(s) * modes.slope(i, s); });
    p.C_mbl(i) = integrate(a, b, breaks, [&](double s) { return load(s) * (s - x_cg) * modes.slope(i, s); });
    p.C_Abl(i) = integrate(a, b, breaks, [&](double s) { return load(s) * modes.value(i, s); });
    for (int k = 0; k < 3; ++k) {
      p.C_bl(i, k) = integrate(a, b, breaks, [&](double s) { return load(s) * modes.value(i, s) * modes.slope(k, s); });
      p.C_dbl(i, k) = integrate(a, b, breaks, [&](double s) { return load(s) * modes.value(i, s) * modes.value(k, s); });
    }
  }
}

PhysicalPoint evaluatePhysicalPoint(const VehicleDescription& v, double t, ModeShapeSet* modes_out) {
  PhysicalPoint p;
  p.t = t;
  p.F = v.F(t), p.F_c = v.F_c(t), p.D = v.D(t), p.m = v.m(t), p.I = v.I(t), p.x_cg = v.x_cg(t);
  p.q = v.q(t), p.V = v.V(t), p.mach = v.mach(t), p.altitude = v.altitude(t), p.chi_c = v.chi_c(t);
  const EngineSpec& e = v.engines;
  p.n_E = e.n_E, p.m_E = e.m_E, p.l_E = e.l_E, p.I_E = e.I_E, p.x_E = e.x_E, p.zeta_E = e.zeta_E, p.omega_E = e.omega_E;
  p.x_a = v.x_a, p.x_G = v.x_G, p.x_RG = v.x_RG, p.x_bm = v.bending_moment.station;
  fillSlosh(v, t, p);

  const bool beam = v.bending.model == BendingSpec::Model::Beam;
  const BeamModel model = beam ? beamModelAt(v, t) : BeamModel{};
  const ModeShapeSet modes = beam ? beamModes(v, model) : directModes(v.bending, t);
  fillModeValues(modes, p);
  if (modes_out) *modes_out = modes;

  p.S_A = v.aero.S_A;
  std::vector<double> ax, ad;
  if (v.aero.model == AeroSpec::Model::Point) {
    p.C_Nalpha = v.aero.C_Nalpha(t), p.x_cp = v.aero.x_cp(t);
    for (int i = 0; i < 3; ++i) {  // dC_Nalpha/dx = C_Nalpha delta(x - x_cp)
      const double Y = modes.value(i, p.x_cp), S = modes.slope(i, p.x_cp);
      p.C_Nbl(i) = p.C_Nalpha * S;
      p.C_mbl(i) = p.C_Nalpha * (p.x_cp - p.x_cg) * S;
      p.C_Abl(i) = p.C_Nalpha * Y;
      for (int k = 0; k < 3; ++k) {
        p.C_bl(i, k) = p.C_Nalpha * Y * modes.slope(k, p.x_cp);
        p.C_dbl(i, k) = p.C_Nalpha * Y * modes.value(k, p.x_cp);
      }
    }
  } else {
    ax = v.aero.dist_x, ad = distributionAt(v.aero, t);
    p.C_Nalpha = integrate(ax.front(), ax.back(), ax, [&](double s) { return linearOnGrid(ax, ad, s); });
    if (!(std::abs(p.C_Nalpha) > 0)) throw std::domain_error("aero: the normal-force distribution integrates to zero at " + at(t));
    p.x_cp = integrate(ax.front(), ax.back(), ax, [&](double s) { return s * linearOnGrid(ax, ad, s); }) / p.C_Nalpha;
    aeroIntegrals(ax, ad, p.x_cg, modes, p);
  }

  const BendingMomentSpec& bm = v.bending_moment;
  if (bm.model == BendingMomentSpec::Model::Direct) {
    p.Mp_alpha = bm.Mp_alpha(t), p.Mp_beta = bm.Mp_beta(t);
    for (int i = 0; i < 3; ++i) p.Mp_eta(i) = bm.Mp_eta[i](t);
  } else {
    computedBendingMoment(v, model, modes, ax, ad, p);
  }
  return p;
}

namespace {

struct NodeResult {
  PhysicalPoint p;
  ModeShapeSet modes;
  Section2 c;
  CascadeCoefficients free, locked;
  NodeDiagnostics d;
  std::string cascade_error;  // this node's cascade failure ("" if none)
};

NodeResult computeNode(const VehicleDescription& v, Variant variant, double t) {
  NodeResult n;
  try {
    n.p = evaluatePhysicalPoint(v, t, &n.modes);
  } catch (const std::invalid_argument& e) {
    throw std::domain_error(std::string(e.what()) + " at " + at(t));
  }
  n.c = computeSection2(n.p, variant);
  requireFinite(n.c);
  try {  // the cascade serves the RKG path and the listing; the LU path runs without it
    n.free = computeCascade(n.c, false), n.locked = computeCascade(n.c, true);
    requireFinite(n.free, false, t);
    requireFinite(n.locked, true, t);
  } catch (const std::domain_error& e) {
    n.cascade_error = e.what();
    n.free = n.locked = CascadeCoefficients{};
    n.free.cond_A_se = n.locked.cond_A_se = std::numeric_limits<double>::infinity();
  }
  n.d = diagnose(n.c, variant, n.free, n.locked);
  return n;
}

// Indices [lo, hi] of the nodes covering [t_begin, t_end]: the last node at or before t_begin to
// the first at or after t_end (all nodes when the window reaches past both ends).
std::pair<std::size_t, std::size_t> nodeWindow(const std::vector<double>& nodes, double t_begin, double t_end) {
  std::size_t lo = 0, hi = nodes.size() - 1;
  while (lo + 1 < nodes.size() && nodes[lo + 1] <= t_begin) ++lo;
  while (hi > lo && nodes[hi - 1] >= t_end) --hi;
  return {lo, hi};
}

// Every node on `threads` workers taking the next node index from a shared counter. Each node is
// computed by the same code from the same inputs whichever worker takes it, and lands in its own
// slot, so the result is bitwise the same for every thread count. The first failure in node order
// is rethrown, as a sequential loop would report it.
std::vector<NodeResult> computeNodes(const VehicleDescription& v, Variant variant, const std::vector<double>& times,
                                     int threads) {
  std::vector<NodeResult> out(times.size());
  std::vector<std::exception_ptr> errors(times.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&]() {
    for (std::size_t i; (i = next.fetch_add(1)) < times.size();) {
      try {
        out[i] = computeNode(v, variant, times[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t n_workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), times.size());
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < n_workers; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace

int defaultThreadCount() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

DataProgramResult runDataProgram(const VehicleDescription& v, Variant variant, const DataProgramOptions& o) {
  DataProgramResult r;
  r.variant = variant;
  collectPlaceholders(v, r.placeholders);
  TrajectoryColumns& tr = r.trajectory;
  for (double t : v.nodes) {  // as evaluatePhysicalPoint takes them
    tr.t.push_back(t), tr.altitude.push_back(v.altitude(t)), tr.V.push_back(v.V(t)), tr.mach.push_back(v.mach(t));
    tr.q.push_back(v.q(t)), tr.chi_c.push_back(v.chi_c(t));
  }
  const auto [lo, hi] = nodeWindow(v.nodes, o.t_begin, o.t_end);
  const std::vector<double> times(v.nodes.begin() + static_cast<std::ptrdiff_t>(lo),
                                  v.nodes.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
  for (NodeResult& n : computeNodes(v, variant, times, o.threads > 0 ? o.threads : defaultThreadCount())) {
    if (r.cascade_error.empty()) r.cascade_error = n.cascade_error;
    r.points.push_back(n.p);
    r.modes.push_back(std::move(n.modes));
    r.coefficients.push_back(n.c);
    r.cascade_free.push_back(n.free);
    r.cascade_locked.push_back(n.locked);
    r.diagnostics.push_back(n.d);
  }
  return r;
}

}  // namespace lvsim
