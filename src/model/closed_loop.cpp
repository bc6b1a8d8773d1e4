#include "lvsim/model/closed_loop.hpp"

#include "lvsim/model/double_pair.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace lvsim {

namespace {

// Interpolation weights on one table segment (clamped: outside the knots the end value holds).
struct Segment {
  std::size_t i = 0;
  double a = 1, b = 0, h = 0;  // value = a y_i + b y_{i+1} (+ spline term)
};

// hint (optional, in and out): the segment of the caller's previous time. A caller stepping in
// time mostly stays on it, and then the binary search (about 90 instructions over the reference
// table) is skipped: the hint is taken only where upper_bound would give the same segment.
Segment locate(const std::vector<double>& x, double t, std::size_t* hint = nullptr) {
  Segment s;
  if (x.size() < 2 || t <= x.front()) return s;
  if (t >= x.back()) {
    s.i = x.size() - 2, s.a = 0, s.b = 1, s.h = x.back() - x[s.i];
    return s;
  }
  if (hint && *hint + 1 < x.size() && x[*hint] <= t && t < x[*hint + 1]) {
    s.i = *hint;
  } else {
    s.i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
    if (hint) *hint = s.i;
  }
  s.h = x[s.i + 1] - x[s.i];
  s.b = (t - x[s.i]) / s.h, s.a = 1 - s.b;
  return s;
}

// The Section 2 fields lie in memory as one block of doubles (checked once against visitSection2,
// the one field list; a gap or a member that is not a double throws std::logic_error). The table
// keeps each node's fields in that memory order, so that CoefficientTable::evaluate interpolates
// them in one vectorised loop straight into the struct's block (the visitor, a call per field,
// cost 3 450 instructions per interpolation).
struct Section2Block {
  std::size_t first = 0, n = 0;  // byte offset of the first field, number of fields
};

const Section2Block& section2Block() {
  static const Section2Block block = [] {
    Section2 probe;
    const char* base = reinterpret_cast<const char*>(&probe);
    std::size_t lo = sizeof(Section2), hi = 0, n = 0;
    visitSection2(
        [&](const FieldInfo&, double& x) {
          const auto off = static_cast<std::size_t>(reinterpret_cast<const char*>(&x) - base);
          lo = std::min(lo, off), hi = std::max(hi, off + sizeof(double)), ++n;
        },
        probe);
    if (hi - lo != n * sizeof(double))
      throw std::logic_error("Section2: the fields visitSection2 lists are not one block of doubles");
    return Section2Block{lo, n};
  }();
  return block;
}

// A node's fields in memory order (the table's flat layout).
std::vector<double> section2Values(const Section2& c) {
  const Section2Block& b = section2Block();
  std::vector<double> v(b.n);
  std::memcpy(v.data(), reinterpret_cast<const char*>(&c) + b.first, b.n * sizeof(double));
  return v;
}

std::vector<double> cascadeValues(const CascadeCoefficients& k) {
  std::vector<double> v(k.K.begin(), k.K.end());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v.push_back(k.C(j, i));
  v.insert(v.end(), k.Q.begin(), k.Q.end());
  v.push_back(k.cond_A_se);
  return v;
}

std::string fieldName(const FieldInfo& f) {
  std::string n = f.name;
  if (f.i > 0) n += "(" + std::to_string(f.i) + (f.k > 0 ? "," + std::to_string(f.k) : "") + ")";
  return n;
}

// "rad" with power p of seconds appended: p = 1 "rad s", p = -1 "rad/s", p = 2 "rad s^2".
std::string unitWithSeconds(const std::string& base, int p) {
  if (p == 0) return base;
  const std::string pw = std::abs(p) == 1 ? "" : "^" + std::to_string(std::abs(p));
  return base + (p > 0 ? " s" : "/s") + pw;
}

std::vector<int> sectionOrders(const Cascade& c) {
  std::vector<int> o;
  for (const auto& s : c.sections) o.push_back(static_cast<int>(s.den.size()) - 1);
  return o;
}

// Names/units of a factored filter's states: section k, companion state j carries [input] s^j.
void filterStates(const std::string& name, const std::vector<int>& orders, const std::string& base, int p0,
                  std::vector<std::string>& names, std::vector<std::string>& units) {
  int n = 0;
  for (int order : orders)
    for (int j = 0; j < order; ++j) {
      names.push_back(name + ".x" + std::to_string(++n));
      units.push_back(unitWithSeconds(base, p0 + j));
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// CoefficientTable

CoefficientTable::CoefficientTable(std::vector<double> times, std::vector<Section2> nodes, Interp interp)
    : times_(std::move(times)), nodes_(std::move(nodes)), interp_(interp) {
  if (times_.empty()) throw std::invalid_argument("coefficient table has no nodes");
  if (times_.size() != nodes_.size())
    throw std::invalid_argument("coefficient table: " + std::to_string(times_.size()) + " times but " +
                                std::to_string(nodes_.size()) + " nodes");
  if (long i = firstNonIncreasing(times_); i >= 0)
    throw std::invalid_argument("coefficient table: times not strictly increasing at node " + std::to_string(i + 1));
  std::vector<std::vector<double>> per_node;
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    if (!std::isfinite(times_[n])) throw std::invalid_argument("coefficient table: time of node " + std::to_string(n + 1) + " is not finite");
    Section2 c = nodes_[n];
    visitSection2(
        [&](const FieldInfo& f, double& x) {
          if (!std::isfinite(x))
            throw std::invalid_argument("coefficient table: " + fieldName(f) + " is not finite at node " +
                                        std::to_string(n + 1) + " (t = " + std::to_string(times_[n]) + " s)");
        },
        c);
    per_node.push_back(section2Values(c));
  }
  section2_ = flatten(per_node);
}

CoefficientTable::Flat CoefficientTable::flatten(const std::vector<std::vector<double>>& per_node) const {
  Flat f;
  const std::size_t nn = per_node.size();
  const std::size_t nf = per_node.front().size();
  f.nfield = static_cast<int>(nf);
  f.v.resize(nf * nn);
  for (std::size_t n = 0; n < nn; ++n) std::copy(per_node[n].begin(), per_node[n].end(), f.v.begin() + n * nf);
  if (interp_ == Interp::Cubic) {
    f.d2.resize(f.v.size());
    std::vector<double> y(nn);
    for (std::size_t k = 0; k < nf; ++k) {
      for (std::size_t n = 0; n < nn; ++n) y[n] = per_node[n][k];
      const std::vector<double> d2 = naturalSplineSecondDerivatives(times_, y);
      for (std::size_t n = 0; n < nn; ++n) f.d2[n * nf + k] = d2[n];
    }
  }
  return f;
}

namespace {

// Per field y = a v_i + b v_{i+1} (+ wa d2_i + wb d2_{i+1}) for one field or two (DoublePair):
// the operations of the earlier Eigen array expression, per element in the same order.
template <class V>
V interpolated(V v0, V v1, double a, double b) { return a * v0 + b * v1; }
template <class V>
V interpolated(V v0, V v1, V d0, V d1, double a, double b, double wa, double wb) {
  return interpolated(v0, v1, a, b) + (wa * d0 + wb * d1);
}

}  // namespace

// Into the bytes at `out` (memcpy per pair: `out` may be the fields' block of a Section2), two
// fields at a time without a call per field (an Eigen expression into a buffer and its copy into
// the struct cost 980 instructions per time).
void CoefficientTable::interpolate(const Flat& f, double t, void* out, std::size_t* hint) const {
  const std::size_t nn = times_.size(), nf = static_cast<std::size_t>(f.nfield);
  const double* v0 = f.v.data();
  char* dst = static_cast<char*>(out);
  if (nn == 1) {
    std::memcpy(dst, v0, nf * sizeof(double));
    return;
  }
  const Segment s = locate(times_, t, hint);
  v0 += s.i * nf;
  const double* v1 = v0 + nf;
  std::size_t k = 0;
  if (interp_ == Interp::Cubic && nn > 2) {
    const double wa = (s.a * s.a * s.a - s.a) * s.h * s.h / 6, wb = (s.b * s.b * s.b - s.b) * s.h * s.h / 6;
    const double* d0 = f.d2.data() + s.i * nf;
    const double* d1 = d0 + nf;
    for (; k + 1 < nf; k += 2)
      storePair(dst + k * sizeof(double), interpolated(loadPair(v0 + k), loadPair(v1 + k), loadPair(d0 + k),
                                                       loadPair(d1 + k), s.a, s.b, wa, wb));
    if (k < nf) {
      const double y = interpolated(v0[k], v1[k], d0[k], d1[k], s.a, s.b, wa, wb);
      std::memcpy(dst + k * sizeof(double), &y, sizeof y);
    }
    return;
  }
  for (; k + 1 < nf; k += 2)
    storePair(dst + k * sizeof(double), interpolated(loadPair(v0 + k), loadPair(v1 + k), s.a, s.b));
  if (k < nf) {
    const double y = interpolated(v0[k], v1[k], s.a, s.b);
    std::memcpy(dst + k * sizeof(double), &y, sizeof y);
  }
}

void CoefficientTable::evaluate(double t, Section2& out, std::size_t* segment) const {
  // One interpolation loop straight into the fields' block (no allocation, no buffer).
  interpolate(section2_, t, reinterpret_cast<char*>(&out) + section2Block().first, segment);
  out.t = t;
}

void CoefficientTable::setCascadeTables(std::vector<CascadeCoefficients> free_sets,
                                        std::vector<CascadeCoefficients> locked_sets) {
  if (free_sets.size() != times_.size() || locked_sets.size() != times_.size())
    throw std::invalid_argument("cascade tables: need one free and one locked set per node (" +
                                std::to_string(times_.size()) + "), got " + std::to_string(free_sets.size()) +
                                " and " + std::to_string(locked_sets.size()));
  std::vector<std::vector<double>> f, l;
  for (std::size_t n = 0; n < times_.size(); ++n) {
    if (free_sets[n].locked || !locked_sets[n].locked)
      throw std::invalid_argument("cascade tables: node " + std::to_string(n + 1) + " has the free/locked sets swapped");
    f.push_back(cascadeValues(free_sets[n]));
    l.push_back(cascadeValues(locked_sets[n]));
  }
  cascade_free_ = std::move(free_sets);
  cascade_locked_ = std::move(locked_sets);
  cascade_free_flat_ = flatten(f);
  cascade_locked_flat_ = flatten(l);
}

void CoefficientTable::computeCascadeTables() {
  std::vector<CascadeCoefficients> f, l;
  for (const Section2& c : nodes_) {
    f.push_back(computeCascade(c, false));
    l.push_back(computeCascade(c, true));
  }
  setCascadeTables(std::move(f), std::move(l));
}

void CoefficientTable::evaluateCascade(double t, bool locked, CascadeCoefficients& out, std::size_t* segment) const {
  if (!hasCascadeTables()) throw std::logic_error("coefficient table has no cascade tables");
  double buf[164 + 9 + 10 + 1];
  interpolate(locked ? cascade_locked_flat_ : cascade_free_flat_, t, buf, segment);
  std::copy(buf, buf + 164, out.K.begin());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.C(j, i) = buf[164 + 3 * j + i];
  std::copy(buf + 173, buf + 183, out.Q.begin());
  out.cond_A_se = buf[183];
  out.locked = locked;
}

// ---------------------------------------------------------------------------------------------
// AeroTable2D

AeroTable2D::AeroTable2D(std::vector<double> t, std::vector<double> alpha, Eigen::MatrixXd C_N, Eigen::MatrixXd x_cp)
    : t_(std::move(t)), alpha_(std::move(alpha)), C_N_(std::move(C_N)), x_cp_(std::move(x_cp)) {
  const auto nt = static_cast<Eigen::Index>(t_.size()), na = static_cast<Eigen::Index>(alpha_.size());
  if (nt < 1 || na < 2) throw std::invalid_argument("aero table: need >= 1 time and >= 2 angles of attack");
  if (C_N_.rows() != nt || C_N_.cols() != na || x_cp_.rows() != nt || x_cp_.cols() != na)
    throw std::invalid_argument("aero table: C_N and x_cp must be " + std::to_string(nt) + " x " + std::to_string(na));
  if (firstNonIncreasing(t_) >= 0) throw std::invalid_argument("aero table: times not strictly increasing");
  if (firstNonIncreasing(alpha_) >= 0) throw std::invalid_argument("aero table: angles not strictly increasing");
  if (!C_N_.allFinite() || !x_cp_.allFinite()) throw std::invalid_argument("aero table: non-finite C_N or x_cp");
}

NonlinearAero AeroTable2D::operator()(double t, double alpha) const {
  const bool mirror = alpha_.front() >= 0 && alpha < 0;  // C_N odd, x_cp even in alpha
  const double a = mirror ? -alpha : alpha, sgn = mirror ? -1.0 : 1.0;
  const Segment st = locate(t_, t), sa = locate(alpha_, a);
  const bool inside = a > alpha_.front() && a < alpha_.back();
  const auto it0 = static_cast<Eigen::Index>(st.i), it1 = t_.size() > 1 ? it0 + 1 : it0;
  const auto ia = static_cast<Eigen::Index>(sa.i);
  auto bilinear = [&](const Eigen::MatrixXd& m, double& value, double& slope) {
    const double lo = st.a * m(it0, ia) + st.b * m(it1, ia), hi = st.a * m(it0, ia + 1) + st.b * m(it1, ia + 1);
    value = sa.a * lo + sa.b * hi;
    slope = inside ? (hi - lo) / sa.h : 0.0;
  };
  NonlinearAero r;
  bilinear(C_N_, r.C_N, r.dC_N);
  bilinear(x_cp_, r.x_cp, r.dx_cp);
  r.C_N *= sgn;      // d/dalpha of sgn C(|alpha|) = C'(|alpha|)
  r.dx_cp *= sgn;    // d/dalpha of x(|alpha|) = sgn x'(|alpha|)
  return r;
}

// ---------------------------------------------------------------------------------------------
// ClosedLoopVehicle: construction, layout, names

ClosedLoopVehicle::ClosedLoopVehicle(CoefficientTable coefficients, ControlConfig control, StopConfig stop,
                                     AeroConfig aero, Table1D alpha_w, ClosedLoopOptions options)
    : table_(std::move(coefficients)),
      control_(std::move(control)),
      stop_(stop),
      aero_(std::move(aero)),
      alpha_w_(std::move(alpha_w)),
      options_(options),
      gain_breaks_(control_.gains.breakpoints()),
      cache_t_(std::numeric_limits<double>::quiet_NaN()) {
  if (!(stop_.release_eps >= 0)) throw std::invalid_argument("stop: release_eps must be >= 0");
  if (!(stop_.beta_max > 0)) throw std::invalid_argument("stop: beta_max must be > 0");
  if (aero_.nonlinear && !aero_.table) throw std::invalid_argument("aero: nonlinear option without a C_N/x_cp table");
  if (aero_.nonlinear && !(aero_.alpha_down > 0 && aero_.alpha_down <= aero_.alpha_up))
    throw std::invalid_argument("aero: need 0 < alpha_down <= alpha_up");
  if (!(aero_.v_floor > 0)) throw std::invalid_argument("aero: v_floor must be > 0");
  if (control_.option2_printed_form && control_.option == ControlOption::Two && !control_.actuator)
    throw std::invalid_argument("control: printed Option 2 form (g4 Y'') without the actuator is an algebraic loop");
  if (options_.accel == AccelMethod::CascadeTables && !table_.hasCascadeTables())
    throw std::invalid_argument("acceleration method `tables` needs cascade tables in the coefficient table");

  const FilterConstants& fc = control_.filters;
  const bool one = control_.option == ControlOption::One;
  const Cascade pos = one ? makeF_N(control_.notch, fc) : makeF_pg(fc);
  const Cascade rate = one ? makeF_rg1(fc) : makeF_rg2(fc);
  const Cascade acc = makeF_a(fc);
  pos_ = LinearBlock(pos.realizeFactored());
  rate_ = LinearBlock(rate.realizeFactored());
  accel_ = LinearBlock(acc.realizeFactored());
  pos_orders_ = sectionOrders(pos), rate_orders_ = sectionOrders(rate), accel_orders_ = sectionOrders(acc);

  int n = 2 * kDof;
  auto place = [&](int& start, int& count, Eigen::Index size) {
    start = n, count = static_cast<int>(size), n += count;
  };
  place(lay_.pos, lay_.n_pos, pos_.size());
  place(lay_.rate, lay_.n_rate, rate_.size());
  place(lay_.accel, lay_.n_accel, accel_.size());
  if (control_.use_integral) lay_.z_I = n++;
  if (control_.actuator) {
    actuator_ = LinearBlock(makeActuator().realizeFactored());
    place(lay_.actuator, lay_.n_actuator, actuator_.size());
  }
  n_ = n;
  work_ = Eigen::VectorXd::Zero(n_);
  jac_e_ = Eigen::VectorXd::Zero(n_);
  jac_col_ = Eigen::VectorXd::Zero(n_);
  zero_ = Eigen::VectorXd::Zero(n_);
  if (options_.accel == AccelMethod::CascadeExact) checkCascadeConditioning();
}

void ClosedLoopVehicle::stateLabels(std::vector<std::string>& names, std::vector<std::string>& units) const {
  names = {"beta", "Y", "phi", "eta_1", "eta_2", "eta_3", "Ys_1", "Ys_2", "Ys_3"};
  for (int i = 0; i < kDof; ++i) names.push_back(names[i] + "_dot");
  units = {"rad", "m", "rad", "m", "m", "m", "m", "m", "m",
           "rad/s", "m/s", "rad/s", "m/s", "m/s", "m/s", "m/s", "m/s", "m/s"};
  const bool one = control_.option == ControlOption::One;
  filterStates(one ? "F_N" : "F_pg", pos_orders_, "rad", 0, names, units);
  filterStates("F_rg", rate_orders_, "rad", -1, names, units);
  filterStates("F_a", accel_orders_, "m", -2, names, units);
  if (lay_.z_I >= 0) names.push_back("z_I"), units.push_back("rad s");
  if (control_.actuator) filterStates("A", {2, 2}, "rad", 0, names, units);
}

std::vector<std::string> ClosedLoopVehicle::stateNames() const {
  std::vector<std::string> names, units;
  stateLabels(names, units);
  return names;
}

std::vector<std::string> ClosedLoopVehicle::stateUnits() const {
  std::vector<std::string> names, units;
  stateLabels(names, units);
  return units;
}

std::vector<std::string> ClosedLoopVehicle::outputNames() const {
  std::vector<std::string> n = stateNames();
  for (const char* s : {"alpha", "alpha_w", "beta_c", "beta_A", "q_alpha", "BM_x", "accel", "phi_i", "r_i",
                        "gimbal_mode", "beta_ddot_free", "a0", "a1", "a2", "K_N", "g2", "g3", "g4"})
    n.push_back(s);
  return n;
}

std::vector<std::string> ClosedLoopVehicle::outputUnits() const {
  std::vector<std::string> u = stateUnits();
  for (const char* s : {"rad", "rad", "rad", "rad", "Pa rad", "N m", "m/s^2", "rad", "rad/s", "1", "rad/s^2",
                        "1", "s", "1/s", "1", "rad s^2/m", "rad/m", "rad s/m"})
    u.push_back(s);
  return u;
}

Eigen::VectorXd Outputs::values() const {
  Eigen::VectorXd v(y.size() + 18);
  v << y, alpha, alpha_w, beta_c, beta_A, q_alpha, BM_x, accel, phi_i, r_i, static_cast<double>(gimbal_mode),
      beta_dd_free, gains.a0, gains.a1, gains.a2, gains.K_N, gains.g2, gains.g3, gains.g4;
  return v;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

void ClosedLoopVehicle::updateCoefficients(double t) {
  if (t == cache_t_) return;
  table_.evaluate(t, c_, &segment_);
  k_free_ok_ = k_locked_ok_ = false;  // the cascade sets follow on demand (cascadeSet)
  lu_free_ok_ = lu_held_ok_ = false;  // and so does the LU of M (massLu)
  cache_t_ = t;
}

// The cascade set of one gimbal state at the cached time, computed (exact) or interpolated
// (tables) the first time it is needed there: a step computes only the set its mode uses (a held
// gimbal needs the free set too, for its release witness). The same values as computing both.
const CascadeCoefficients& ClosedLoopVehicle::cascadeSet(bool locked) {
  bool& ok = locked ? k_locked_ok_ : k_free_ok_;
  CascadeCoefficients& k = locked ? k_locked_ : k_free_;
  if (!ok) {
    if (options_.accel == AccelMethod::CascadeExact) {
      computeCascade(c_, locked, k, false);  // conditioning checked at construction
    } else {
      table_.evaluateCascade(cache_t_, locked, k, &segment_);
    }
    ok = true;
  }
  return k;
}

// The LU of M at the cached time, factored the first time a gimbal state needs it there: M
// depends on the coefficients and on whether the gimbal is held, not on the state, so CVODE's
// Newton iterations and the Jacobian's 28 tangent evaluations at one time share one factorization
// (the same factorization and solve as factoring at every call, so the same numbers bit for bit).
const Eigen::PartialPivLU<Mat9>& ClosedLoopVehicle::massLu(GimbalMode mode) {
  const bool held = mode != GimbalMode::Free;
  bool& ok = held ? lu_held_ok_ : lu_free_ok_;
  Eigen::PartialPivLU<Mat9>& lu = held ? lu_held_ : lu_free_;
  if (!ok) {
    lu.compute(assembleMassMatrix(c_, mode));
    ok = true;
  }
  return lu;
}

std::vector<CascadeCheckPoint> cascadeConditioning(const CoefficientTable& table) {
  const std::vector<double>& t = table.breakpoints();
  std::vector<CascadeCheckPoint> points;
  Section2 c;
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (bool midpoint : {false, true}) {
      if (midpoint && i + 1 == t.size()) break;
      table.evaluate(midpoint ? 0.5 * (t[i] + t[i + 1]) : t[i], c);
      for (bool locked : {false, true}) {
        CascadeCheckPoint p;
        p.t = c.t, p.locked = locked, p.midpoint = midpoint;
        try {
          p.cond_A_se = computeCascade(c, locked).cond_A_se;
        } catch (const std::domain_error& e) {
          p.error = e.what();
        }
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

// The exact cascade skips computeCascade's two 3x3 SVDs at every evaluation (they were 60 % of an
// RKG exact run): A_se and the Q matrix are checked here once instead, at the check points of
// cascadeConditioning; the first failed one throws its std::domain_error (naming the time).
// Between those points nothing is checked: an exactly singular pivot there gives a non-finite
// inverse, which rhs() reports as a non-finite derivative, but a nearly singular one goes through
// (docs/performance.md, "RKG exact").
void ClosedLoopVehicle::checkCascadeConditioning() const {
  for (const CascadeCheckPoint& p : cascadeConditioning(table_))
    if (!p.error.empty()) throw std::domain_error(p.error);
}

// The wind alpha_w(t) is kept for the evaluations at one time, like the coefficients (its table
// search was 3 % of an RKG exact run).
ClosedLoopVehicle::Affine ClosedLoopVehicle::realAffine(double t) {
  if (t != wind_t_) wind_ = alpha_w_.empty() ? 0.0 : alpha_w_(t), wind_t_ = t;
  Affine a;
  a.alpha_w = wind_;
  a.beta_max = stop_.beta_max;
  return a;
}

RigidAero ClosedLoopVehicle::rigidAero(double t, double alpha, const Affine& a) const {
  if (a.tangent) return {a.dAero_Y * alpha, a.dAero_phi * alpha};
  if (!aero_table_active_) return linearRigidAero(c_, alpha);
  const NonlinearAero n = aero_.table(t, alpha);  // E26: A_t alpha -> q S_A C_N/m, A_r alpha -> ... (x_cg - x_cp)/I
  return {c_.qS_m * n.C_N, -c_.qS_I * n.C_N * (c_.x_cg - n.x_cp)};
}

Vec9 ClosedLoopVehicle::accelerations(const Vec9& q, const Vec9& qd, double beta_A, double alpha,
                                      const RigidAero& aero, GimbalMode mode, double beta_max) {
  if (options_.accel == AccelMethod::LU)
    return massLu(mode).solve(assembleForcing(c_, q, qd, beta_A, alpha, aero, mode, beta_max));
  return cascadeAccelerations(cascadeSet(mode != GimbalMode::Free), c_, q, qd, beta_A, alpha, aero, mode,
                              beta_max);
}

// The whole closed loop at (t, y). Every step is affine in y; with a.tangent the constant parts
// (wind, stop angle, aero offset) vanish, so the same code yields the Jacobian's columns.
void ClosedLoopVehicle::evaluate(double t, const double* y, GimbalMode mode, const Affine& a, Signals& s,
                                 double* ydot, MassRequest* mass) {
  updateCoefficients(t);
  const Section2& c = c_;
  const Gains g = gainsAt(t);
  const Vec9 q = Eigen::Map<const Vec9>(y), qd = Eigen::Map<const Vec9>(y + kDof);
  const bool one = control_.option == ControlOption::One;
  const double z_I = lay_.z_I >= 0 ? y[lay_.z_I] : 0.0;
  const double a2 = lay_.z_I >= 0 ? g.a2 : 0.0;

  s.alpha_w = a.tangent ? 0.0 : a.alpha_w;
  s.alpha = angleOfAttack(c, q, qd, s.alpha_w, aero_.v_floor);
  const Sensors gyro = sensorSignals(c, q, qd, Vec9::Zero(), s.alpha);  // phi_i, r_i need no q''
  s.phi_i = gyro.phi_i, s.r_i = gyro.rate;

  // beta_c from states only: F_N, F_pg, F_rg (Option 2) and F_a are strictly proper; F_rg of
  // Option 1 has feed-through but feeds F_N's input, not beta_c (no algebraic loop, notes §6).
  const double* x_pos = y + lay_.pos;
  const double* x_rate = y + lay_.rate;
  const double* x_acc = y + lay_.accel;
  const double rg = rate_.output(x_rate, s.r_i);
  const double fa = accel_.output(x_acc, 0.0);
  double u_pos, pos_out;
  if (one) {
    u_pos = g.a0 * s.phi_i + a2 * z_I + g.a1 * rg;
    pos_out = pos_.output(x_pos, u_pos);
    s.beta_c = g.K_N * (pos_out + g.g2 * fa + g.g3 * q(kY) + g.g4 * qd(kY));
  } else {
    u_pos = s.phi_i;
    pos_out = pos_.output(x_pos, u_pos);  // w = F_pg phi_i
    s.beta_c = g.a0 * pos_out + a2 * z_I + g.a1 * rg + g.g2 * fa;
    if (!control_.option2_printed_form) s.beta_c += g.g3 * q(kY) + g.g4 * qd(kY);
  }
  s.beta_A = control_.actuator ? actuator_.output(y + lay_.actuator, s.beta_c) : s.beta_c;

  const RigidAero aero = rigidAero(t, s.alpha, a);
  if (mass) {
    mass->sys = assembleMassSystem(c_, q, qd, s.beta_A, s.alpha, aero, mode, a.beta_max);
    s.qdd = mass->qdd;
  } else {
    s.qdd = accelerations(q, qd, s.beta_A, s.alpha, aero, mode, a.beta_max);
  }
  const Sensors sens = sensorSignals(c, q, qd, s.qdd, s.alpha);
  s.accel = sens.accel, s.bm = sens.bending_moment;
  if (!one && control_.option2_printed_form) s.beta_c += g.g3 * qd(kY) + g.g4 * s.qdd(kY);  // E8 as printed

  if (!ydot) return;
  std::memcpy(ydot, qd.data(), kDof * sizeof(double));  // (an element loop: 64 instructions)
  std::memcpy(ydot + kDof, s.qdd.data(), kDof * sizeof(double));
  if (mode != GimbalMode::Free) ydot[kBeta] = ydot[kDof + kBeta] = 0.0;  // beta held at the stop
  rate_.derivative(x_rate, s.r_i, ydot + lay_.rate);
  pos_.derivative(x_pos, u_pos, ydot + lay_.pos);
  accel_.derivative(x_acc, s.accel, ydot + lay_.accel);
  if (lay_.z_I >= 0) ydot[lay_.z_I] = one ? s.phi_i : pos_out;  // z_I' = phi_i (1) or w (2)
  if (control_.actuator) actuator_.derivative(y + lay_.actuator, s.beta_c, ydot + lay_.actuator);
}

void ClosedLoopVehicle::requireFinite(double t, const double* ydot) const {
  // x * 0 is 0 for a finite x and NaN otherwise: one (vectorised) sum tells whether all are
  // finite (a branch per element cost 220 instructions per RHS call); the loop below names the
  // first that is not.
  if ((Eigen::Map<const Eigen::ArrayXd>(ydot, n_) * 0.0).sum() == 0.0) return;
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(ydot[i]))
      throw std::runtime_error("closed loop: non-finite derivative of " + stateNames()[i] + " at t = " +
                               std::to_string(t) + " s");
}

void ClosedLoopVehicle::rhs(double t, const double* y, double* ydot) {
  Signals s;
  evaluate(t, y, gimbal_, realAffine(t), s, ydot);
  requireFinite(t, ydot);
}

void ClosedLoopVehicle::jacobian(double t, const double* y, Eigen::MatrixXd& J) {
  Affine a;
  a.tangent = true;
  updateCoefficients(t);
  if (aero_table_active_) {
    Signals s;
    evaluate(t, y, gimbal_, realAffine(t), s, nullptr);  // alpha at the point
    const NonlinearAero n = aero_.table(t, s.alpha);
    a.dAero_Y = c_.qS_m * n.dC_N;
    a.dAero_phi = -c_.qS_I * (n.dC_N * (c_.x_cg - n.x_cp) - n.C_N * n.dx_cp);
  } else {
    a.dAero_Y = c_.A_t, a.dAero_phi = -c_.A_r;
  }
  J.resize(n_, n_);
  Eigen::VectorXd &e = jac_e_, &col = jac_col_;
  e.setZero();
  Signals s;
  for (int k = 0; k < n_; ++k) {
    e(k) = 1.0;
    evaluate(t, e.data(), gimbal_, a, s, col.data());
    J.col(k) = col;
    e(k) = 0.0;
  }
}

void ClosedLoopVehicle::massMatrix(double t, Eigen::MatrixXd& M) {
  M = Eigen::MatrixXd::Identity(n_, n_);
  // The q'' coefficients of the other rows: the tangent map at y = 0 with q'' = e_k.
  Affine a;
  a.tangent = true;
  MassRequest req;
  Signals s;
  const Eigen::VectorXd& zero = zero_;
  Eigen::VectorXd& col = jac_col_;
  const int rest = n_ - 2 * kDof;
  for (int k = 0; k < kDof; ++k) {
    req.qdd = Vec9::Unit(k);
    evaluate(t, zero.data(), gimbal_, a, s, col.data(), &req);
    M.block(2 * kDof, kDof + k, rest, 1) = -col.tail(rest);
  }
  M.block<kDof, kDof>(kDof, kDof) = req.sys.M;
}

void ClosedLoopVehicle::forcing(double t, const double* y, double* F) {
  MassRequest req;
  Signals s;
  evaluate(t, y, gimbal_, realAffine(t), s, F, &req);
  for (int i = 0; i < kDof; ++i) F[kDof + i] = req.sys.f(i);
}

Outputs ClosedLoopVehicle::outputs(double t, const double* y, double* ydot) {
  Signals s;
  evaluate(t, y, gimbal_, realAffine(t), s, ydot);
  if (ydot) requireFinite(t, ydot);
  Outputs o;
  o.t = t;
  o.y = Eigen::Map<const Eigen::VectorXd>(y, n_);
  o.alpha = s.alpha, o.alpha_w = s.alpha_w, o.beta_c = s.beta_c, o.beta_A = s.beta_A;
  o.q_alpha = c_.q * s.alpha, o.BM_x = s.bm, o.accel = s.accel, o.phi_i = s.phi_i, o.r_i = s.r_i;
  o.gimbal_mode = stopSide(gimbal_);
  o.beta_dd_free = gimbal_ == GimbalMode::Free ? s.qdd(kBeta) : freeGimbalAcceleration(t, y, stopSide(gimbal_));
  o.gains = gainsAt(t);
  if (lay_.z_I < 0) o.gains.a2 = 0.0;  // no integrator state: the loop applies no a2 (as evaluate)
  return o;
}

double ClosedLoopVehicle::freeGimbalAcceleration(double t, const double* y, int s) {
  work_ = Eigen::Map<const Eigen::VectorXd>(y, n_);
  work_(kBeta) = s * stop_.beta_max;
  work_(kDof + kBeta) = 0.0;
  Signals sig;
  evaluate(t, work_.data(), GimbalMode::Free, realAffine(t), sig, nullptr);
  return sig.qdd(kBeta);
}

Linearization ClosedLoopVehicle::linearize(double t, const double* y) {
  Linearization L;
  jacobian(t, y, L.J);
  Eigen::VectorXd ydot(n_);
  rhs(t, y, ydot.data());
  L.b = ydot - L.J * Eigen::Map<const Eigen::VectorXd>(y, n_);
  L.eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(L.J, false).eigenvalues();
  L.stiffness_ratio = stiffnessRatio(L.eigenvalues);
  return L;
}

double stiffnessRatio(const Eigen::VectorXcd& lambda) {
  if (lambda.size() == 0) return 0.0;
  const double lmax = lambda.cwiseAbs().maxCoeff();
  double hi = 0, lo = std::numeric_limits<double>::infinity();
  for (const auto& l : lambda)
    if (l.real() < -kEigenRoundingTol * lmax) hi = std::max(hi, -l.real()), lo = std::min(lo, -l.real());
  return hi > 0 ? hi / lo : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Modes, witnesses and resets (notes §5)

namespace {
bool stopEvents(const StopConfig& s) { return s.enabled && s.rule != StopRule::clamp1967; }
}  // namespace

const ClosedLoopVehicle::Witness& ClosedLoopVehicle::WitnessSet::at(int i) const {
  if (i < 0 || i >= n) throw std::out_of_range("closed loop: witness index " + std::to_string(i));
  return w[static_cast<std::size_t>(i)];
}

// Free: the two stops (rising through +beta_max, falling through -beta_max); held: the release
// (s beta''_free + eps falls through 0); nonlinear aero: |alpha| through the switch angle.
ClosedLoopVehicle::WitnessSet ClosedLoopVehicle::activeWitnesses() const {
  WitnessSet set;
  auto add = [&set](WitnessKind k, const char* name, int dir) { set.w[static_cast<std::size_t>(set.n++)] = {k, name, dir}; };
  if (stopEvents(stop_)) {
    if (gimbal_ == GimbalMode::Free) {
      add(WitnessKind::StopPos, "stop_pos", +1);
      add(WitnessKind::StopNeg, "stop_neg", -1);
    } else {
      add(WitnessKind::Release, "release", -1);
    }
  }
  if (aero_.nonlinear) {
    if (aero_table_active_) add(WitnessKind::Aero, "aero_down", -1);
    else add(WitnessKind::Aero, "aero_up", +1);
  }
  return set;
}

double ClosedLoopVehicle::absAlpha(double t, const double* y) {
  Signals s;
  evaluate(t, y, gimbal_, realAffine(t), s, nullptr);
  return std::abs(s.alpha);
}

void ClosedLoopVehicle::witnesses(double t, const double* y, double* g) {
  const WitnessSet set = activeWitnesses();
  for (int i = 0; i < set.n; ++i) {
    switch (set.at(i).kind) {
      case WitnessKind::StopPos: g[i] = y[kBeta] - stop_.beta_max; break;
      case WitnessKind::StopNeg: g[i] = y[kBeta] + stop_.beta_max; break;
      case WitnessKind::Release: {
        const int s = stopSide(gimbal_);
        g[i] = s * freeGimbalAcceleration(t, y, s) + stop_.release_eps;
        break;
      }
      case WitnessKind::Aero:
        g[i] = absAlpha(t, y) - (aero_table_active_ ? aero_.alpha_down : aero_.alpha_up);
        break;
    }
  }
}

void ClosedLoopVehicle::contact(double t, Eigen::VectorXd& y, int s, EventRecord& ev) {
  y(kBeta) = s * stop_.beta_max;
  if (stop_.impact == ImpactLaw::Seed) {
    y(kDof + kBeta) = 0.0;
  } else {
    updateCoefficients(t);
    const Mat9 M = assembleMassSystem(c_, Vec9::Zero(), Vec9::Zero(), 0, 0, {}, GimbalMode::Free, 0).M;
    y.segment<kDof>(kDof) = momentumImpact(M, y.segment<kDof>(kDof));
    y(kDof + kBeta) = 0.0;  // exactly (the impulse leaves rounding)
  }
  ev.detail = freeGimbalAcceleration(t, y.data(), s);
  if (s * ev.detail > 0) {
    gimbal_ = s > 0 ? GimbalMode::StuckPos : GimbalMode::StuckNeg;
    ev.kind = s > 0 ? "stick_pos" : "stick_neg";
  } else {
    ev.kind = "graze";
  }
}

void ClosedLoopVehicle::release(double t, Eigen::VectorXd& y, EventRecord& ev) {
  // The stuck mode holds beta = s beta_max, beta' = 0 exactly; a root state from a dense output can
  // miss them by rounding (ARKODE's Lagrange interpolant: its weights sum to 1 only to rounding),
  // which checkModeExit would then read as a new contact (a spurious graze at the release).
  y(kBeta) = stopSide(gimbal_) * stop_.beta_max;
  y(kDof + kBeta) = 0.0;
  ev.detail = freeGimbalAcceleration(t, y.data(), stopSide(gimbal_));
  gimbal_ = GimbalMode::Free;
  ev.kind = "release";
}

bool ClosedLoopVehicle::handleWitness(double t, Eigen::VectorXd& y, int i, int direction, EventRecord& ev) {
  const Witness w = activeWitnesses().at(i);
  if (direction != 0 && direction != w.direction) return false;
  ev.t = t, ev.witness = i, ev.witness_name = w.name, ev.direction = direction, ev.mode_before = mode(), ev.y_before = y;
  switch (w.kind) {
    case WitnessKind::Aero:
      aero_table_active_ = !aero_table_active_;
      ev.kind = "aero_switch";
      ev.detail = absAlpha(t, y.data());
      break;
    case WitnessKind::StopPos: contact(t, y, +1, ev); break;
    case WitnessKind::StopNeg: contact(t, y, -1, ev); break;
    case WitnessKind::Release: release(t, y, ev); break;
  }
  ev.mode_after = mode(), ev.y_after = y;
  return true;
}

bool ClosedLoopVehicle::checkModeExit(double t, Eigen::VectorXd& y, EventRecord& ev) {
  ev.t = t, ev.witness = -1, ev.direction = 0, ev.mode_before = mode(), ev.y_before = y;
  bool switched = false;
  if (stopEvents(stop_)) {
    if (gimbal_ == GimbalMode::Free) {
      for (int s : {+1, -1}) {
        if (s * y(kBeta) < stop_.beta_max) continue;
        // At or past the stop: contact unless resting there with the engine pulled inward.
        if (s * y(kBeta) > stop_.beta_max || s * y(kDof + kBeta) > 0 || s * freeGimbalAcceleration(t, y.data(), s) > 0) {
          contact(t, y, s, ev);
          switched = true;
          break;
        }
      }
    } else if (stopSide(gimbal_) * freeGimbalAcceleration(t, y.data(), stopSide(gimbal_)) + stop_.release_eps < 0) {
      release(t, y, ev);
      switched = true;
    }
  }
  if (!switched && aero_.nonlinear) {
    const double a = absAlpha(t, y.data());
    if (aero_table_active_ ? a < aero_.alpha_down : a > aero_.alpha_up) {
      aero_table_active_ = !aero_table_active_;
      ev.kind = "aero_switch", ev.detail = a;
      switched = true;
    }
  }
  ev.mode_after = mode(), ev.y_after = y;
  return switched;
}

bool ClosedLoopVehicle::postStep(double /*t*/, Eigen::VectorXd& y) {
  if (!stop_.enabled || stop_.rule != StopRule::clamp1967 || std::abs(y(kBeta)) <= stop_.beta_max) return false;
  y(kBeta) = std::copysign(stop_.beta_max, y(kBeta));  // seed: beta = sign(beta) 5.15 deg, beta' = 0
  y(kDof + kBeta) = 0.0;
  return true;
}

void ClosedLoopVehicle::setMode(int m) {
  const bool aero = m >= 2;
  const int g = aero ? m - 3 : m;
  if (g < -1 || g > 1 || (aero && !aero_.nonlinear))
    throw std::invalid_argument("closed loop: invalid mode " + std::to_string(m));
  gimbal_ = static_cast<GimbalMode>(g);
  aero_table_active_ = aero;
}

// A gain switch that ends the current segment is seen from the left: the smooth extension of the
// segment's own piece (an integrator stopping exactly at the switch must not see the new gains).
// The value depends on t and on the segment's start only, so it is kept for the evaluations at
// one time (the RHS calls of a stage, the Jacobian's columns, the recorder) and recomputed when
// either changes: the same value at a switch time as computing it at every call.
const Gains& ClosedLoopVehicle::gainsAt(double t) {
  if (t == gains_t_ && segment_t0_ == gains_t0_) return gains_;
  const bool ends_segment = t > segment_t0_ && std::binary_search(gain_breaks_.begin(), gain_breaks_.end(), t);
  gains_ = ends_segment ? control_.gains.leftLimit(t) : control_.gains.evaluate(t);
  gains_t_ = t, gains_t0_ = segment_t0_;
  return gains_;
}

std::vector<double> ClosedLoopVehicle::breakpoints(double t0, double t1) const {
  std::vector<double> all = control_.gains.breakpoints();
  if (options_.coefficient_breaks) all.insert(all.end(), table_.breakpoints().begin(), table_.breakpoints().end());
  if (options_.wind_breaks && !alpha_w_.empty()) all.insert(all.end(), alpha_w_.x().begin(), alpha_w_.x().end());
  std::vector<double> out;
  for (double b : all)
    if (b > t0 && b <= t1) out.push_back(b);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Eigen::VectorXd affineSolution(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, const Eigen::VectorXd& y0,
                               double t) {
  const Eigen::Index n = J.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = J * t;
  A.topRightCorner(n, 1) = b * t;
  Eigen::VectorXd z(n + 1);
  z << y0, 1.0;
  const Eigen::MatrixXd E = A.exp();
  return (E * z).head(n);
}

}  // namespace lvsim
