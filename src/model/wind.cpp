#include "lvsim/model/wind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace lvsim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Table1D with the column named in its error message.
Table1D namedTable(const std::string& name, std::vector<double> x, std::vector<double> y,
                   Interp interp = Interp::Linear) {
  try {
    return Table1D(std::move(x), std::move(y), interp);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
}

// Root of g on [a, b] with g(a), g(b) of opposite sign (or zero), by bisection to machine precision.
template <class G>
double bisect(G g, double a, double b) {
  double ga = g(a);
  if (ga == 0) return a;
  if (g(b) == 0) return b;
  for (int it = 0; it < 200 && b - a > 1e-12 * std::max(1.0, std::fabs(a) + std::fabs(b)); ++it) {
    const double m = 0.5 * (a + b), gm = g(m);
    if ((gm < 0) == (ga < 0)) { a = m; ga = gm; } else { b = m; }
  }
  return 0.5 * (a + b);
}

void sortUnique(std::vector<double>& v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  v.swap(out);
}

// Sorted union of groups given in priority order: a point within 1e-6 m of a point already taken
// (from its own or an earlier group) is dropped, so h_ref and the breaks stay exact knots.
std::vector<double> mergeKnots(const std::vector<std::vector<double>>& groups) {
  constexpr double tol = 1e-6;
  std::vector<double> out;
  for (const auto& g : groups)
    for (double x : g) {
      const auto it = std::lower_bound(out.begin(), out.end(), x - tol);
      if (it == out.end() || *it > x + tol) out.insert(std::lower_bound(out.begin(), out.end(), x), x);
    }
  return out;
}

void checkShear(const ShearTable& s, const std::string& name) {
  const auto& x = s.dW.x();
  const auto& y = s.dW.y();
  if (x.empty()) throw std::invalid_argument(name + ": shear table is empty");
  if (x.front() != 1000.0)
    throw std::invalid_argument(name + ": first layer thickness must be 1 km (the Delta h^" +
                                std::to_string(s.exponent) + " law covers thinner layers), got " +
                                std::to_string(x.front()) + " m");
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] < 0) throw std::invalid_argument(name + ": negative speed change at knot " + std::to_string(i + 1));
    if (i > 0 && y[i] < y[i - 1])
      throw std::invalid_argument(name + ": speed change decreases with layer thickness at knot " +
                                  std::to_string(i + 1));
  }
  if (!(s.exponent > 0 && s.exponent <= 1))
    throw std::invalid_argument(name + ": thin-layer exponent must be in (0, 1]");
}

// The envelope-touching construction shared by the synthetic and reversed-shear profiles.
class EnvelopeTouching {
 public:
  EnvelopeTouching(const SyntheticSpec& s, double h_ref, const ShearTable& below,
                   const ShearTable& above, const Gust* gust)
      : s_(s), h_ref_(h_ref), w_ref_(s.envelope(h_ref)), below_(below), above_(above), gust_(gust) {}

  // 0: clipped at zero, 1: on the shear curve, 2: clipped at the envelope.
  int branch(double h) const {
    const double c = shearCurve(h);
    if (c >= s_.envelope(h)) return 2;
    return c <= 0 ? 0 : 1;
  }
  double speed(double h) const {
    const double base = std::min(std::max(shearCurve(h), 0.0), s_.envelope(h));
    return gust_ ? base + gustSpeed(*gust_, h - h_ref_) : base;
  }

  WindProfile tabulate(const std::string& label) const {
    const auto& he = s_.envelope.x();
    const double h0 = he.front(), h1 = he.back();
    std::vector<double> breaks;
    for (double dh : below_.dW.x()) breaks.push_back(h_ref_ - dh);
    for (double dh : above_.dW.x()) breaks.push_back(h_ref_ + dh);
    for (double h : he)
      if (branch(h) == 2) breaks.push_back(h);
    std::vector<double> exact(he.begin(), he.end()), fill;
    if (gust_ && gust_->amplitude > 0) addGustKnots(exact, breaks);
    for (long i = 0; h0 + i * s_.sample_step < h1; ++i) fill.push_back(h0 + i * s_.sample_step);
    // Geometric layers 1 km down to 0.5 m resolve the Delta h^0.7 cusp at h_ref.
    for (double dh = 1000.0; dh > 0.5; dh /= 1.25) { fill.push_back(h_ref_ - dh); fill.push_back(h_ref_ + dh); }
    auto inside = [&](std::vector<double> v) {
      v.erase(std::remove_if(v.begin(), v.end(), [&](double h) { return h < h0 || h > h1; }), v.end());
      return v;
    };
    std::vector<double> knots = mergeKnots({{h_ref_}, inside(breaks), exact, inside(fill)});
    const std::vector<double> switches = branchSwitches(knots);
    knots = mergeKnots({knots, switches});
    breaks = mergeKnots({{h_ref_}, inside(breaks), switches});

    std::vector<double> w(knots.size());
    for (std::size_t i = 0; i < knots.size(); ++i) w[i] = speed(knots[i]);
    WindProfile p;
    p.speed = Table1D(knots, w);
    p.h_breaks = breaks;
    p.label = label;
    return p;
  }

 private:
  double shearCurve(double h) const {
    return h < h_ref_ ? w_ref_ - shearSpeedChange(below_, h_ref_ - h)
                      : w_ref_ - shearSpeedChange(above_, h - h_ref_);
  }
  void addGustKnots(std::vector<double>& knots, std::vector<double>& breaks) const {
    const double half = 0.5 * gust_->thickness;
    if (gust_->shape == GustShape::QuasiSquare) {
      for (double dh : {-half, -half + gust_->ramp, half - gust_->ramp, half}) {
        knots.push_back(h_ref_ + dh);
        breaks.push_back(h_ref_ + dh);
      }
    } else {  // 1-cos is C1 at its edges: knots only (64 segments, interpolation error <= 6e-4 A)
      for (int i = 0; i <= 64; ++i) knots.push_back(h_ref_ - half + gust_->thickness * i / 64.0);
    }
  }
  // Altitudes between knots where the clamp switches branch (kinks).
  std::vector<double> branchSwitches(const std::vector<double>& knots) const {
    std::vector<double> out;
    for (std::size_t i = 1; i < knots.size(); ++i) {
      const int b0 = branch(knots[i - 1]), b1 = branch(knots[i]);
      if (b0 != b1) out.push_back(bisect([&](double h) { return branch(h) == b0 ? -1.0 : 1.0; }, knots[i - 1], knots[i]));
    }
    return out;
  }

  const SyntheticSpec& s_;
  double h_ref_, w_ref_;
  const ShearTable& below_;
  const ShearTable& above_;
  const Gust* gust_;
};

void checkReference(const SyntheticSpec& s, double h_ref) {
  validate(s);
  const auto& he = s.envelope.x();
  if (!(h_ref >= he.front() && h_ref <= he.back()))
    throw std::invalid_argument("reference altitude " + std::to_string(h_ref) +
                                " m is outside the envelope's range [" + std::to_string(he.front()) + ", " +
                                std::to_string(he.back()) + "] m");
}

}  // namespace

double WindProfile::directionFromAt(double h) const {
  if (!hasDirection()) throw std::logic_error("wind profile '" + label + "' has no direction");
  const double d = std::fmod(direction_from(h), 360.0);
  return d < 0 ? d + 360.0 : d;
}

WindProfile measuredProfile(std::vector<double> h, std::vector<double> speed,
                            std::vector<double> direction_from_deg, std::string label) {
  for (std::size_t i = 0; i < speed.size(); ++i)
    if (speed[i] < 0) throw std::invalid_argument("speed: negative wind speed at knot " + std::to_string(i + 1));
  for (std::size_t i = 1; i < direction_from_deg.size(); ++i) {
    const double step = std::remainder(direction_from_deg[i] - direction_from_deg[i - 1], 360.0);
    direction_from_deg[i] = direction_from_deg[i - 1] + step;  // shorter way round
  }
  WindProfile p;
  p.h_breaks = h;
  p.speed = namedTable("speed", h, std::move(speed));
  p.direction_from = namedTable("direction", std::move(h), std::move(direction_from_deg));
  p.label = std::move(label);
  return p;
}

WindProfile calmProfile() {
  WindProfile p;
  p.speed = Table1D({0.0}, {0.0});
  p.label = "calm";
  return p;
}

WindComponents projectWind(double speed, double direction_from_deg, double azimuth_deg) {
  const double d = (direction_from_deg - azimuth_deg) * kDeg;  // the wind blows toward from + 180 deg
  return {-speed * std::cos(d), -speed * std::sin(d)};
}

double gustSpeed(const Gust& g, double dh) {
  const double half = 0.5 * g.thickness, a = std::fabs(dh);
  if (g.amplitude == 0.0 || a >= half) return 0.0;
  if (g.shape == GustShape::OneMinusCos) return 0.5 * g.amplitude * (1.0 - std::cos(2.0 * kPi * (dh + half) / g.thickness));
  return a <= half - g.ramp ? g.amplitude : g.amplitude * (half - a) / g.ramp;
}

double shearSpeedChange(const ShearTable& s, double dh) {
  if (dh < 0) throw std::invalid_argument("layer thickness must be >= 0");
  if (dh >= 1000.0) return s.dW(dh);
  return s.dW(1000.0) * std::pow(dh / 1000.0, s.exponent);
}

void validate(const SyntheticSpec& s) {
  const auto& we = s.envelope.y();
  if (we.size() < 2) throw std::invalid_argument("envelope: needs at least 2 knots");
  for (std::size_t i = 0; i < we.size(); ++i)
    if (we[i] < 0) throw std::invalid_argument("envelope: negative speed at knot " + std::to_string(i + 1));
  checkShear(s.buildup, "shear build-up");
  checkShear(s.backoff, "shear back-off");
  const Gust& g = s.gust;
  if (!std::isfinite(g.amplitude) || g.amplitude < 0) throw std::invalid_argument("gust: amplitude must be >= 0");
  if (g.amplitude > 0 && !(g.thickness > 0)) throw std::invalid_argument("gust: thickness must be > 0");
  if (g.amplitude > 0 && g.shape == GustShape::QuasiSquare && !(g.ramp > 0 && g.ramp <= 0.5 * g.thickness))
    throw std::invalid_argument("gust: ramp must be in (0, thickness/2] for a quasi-square gust");
  if (!(s.sample_step > 0)) throw std::invalid_argument("sample_step must be > 0");
}

WindProfile syntheticProfile(const SyntheticSpec& s, double h_ref) {
  checkReference(s, h_ref);
  return EnvelopeTouching(s, h_ref, s.buildup, s.backoff, &s.gust).tabulate("synthetic");
}

WindProfile reversedShearProfile(const SyntheticSpec& s, double h_ref) {
  checkReference(s, h_ref);
  return EnvelopeTouching(s, h_ref, s.backoff, s.buildup, nullptr).tabulate("reversed shear");
}

ReferenceTrajectory ReferenceTrajectory::fromColumns(const std::vector<double>& t, const std::vector<double>& h,
                                                     const std::vector<double>& V, const std::vector<double>& Mach,
                                                     const std::vector<double>& q, const std::vector<double>& chi_c,
                                                     Interp interp) {
  if (t.size() < 2) throw std::invalid_argument("trajectory: needs at least 2 samples");
  for (const auto* col : {&V, &Mach, &q})
    for (std::size_t i = 0; i < col->size(); ++i)
      if ((*col)[i] < 0)
        throw std::invalid_argument(std::string(col == &V ? "V" : col == &Mach ? "Mach" : "q") +
                                    ": negative value at sample " + std::to_string(i + 1));
  ReferenceTrajectory tr;
  tr.altitude = namedTable("altitude", t, h, interp);
  tr.V = namedTable("V", t, V, interp);
  tr.Mach = namedTable("Mach", t, Mach, interp);
  tr.q = namedTable("q", t, q, interp);
  tr.chi_c = namedTable("chi_c", t, chi_c, interp);
  return tr;
}

double firstCrossing(const Table1D& f, double level) {
  const auto& x = f.x();
  const auto& y = f.y();
  if (y.front() >= level) return x.front();
  for (std::size_t i = 1; i < x.size(); ++i)
    if (y[i] >= level) return bisect([&](double s) { return f(s) - level; }, x[i - 1], x[i]);
  return std::numeric_limits<double>::quiet_NaN();
}

double argMax(const Table1D& f) {
  const auto& x = f.x();
  const auto& y = f.y();
  double best = x[static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin())];
  if (f.interp() != Interp::Cubic) return best;
  for (std::size_t i = 1; i < x.size(); ++i) {  // interior maxima: slope + to -
    if (!(f.derivative(x[i - 1]) > 0 && f.derivative(x[i]) < 0)) continue;
    const double xm = bisect([&](double s) { return -f.derivative(s); }, x[i - 1], x[i]);
    if (f(xm) > f(best)) best = xm;
  }
  return best;
}

double argMaxSlope(const Table1D& f) {
  const auto& x = f.x();
  const auto& y = f.y();
  if (x.size() < 2) return x.front();
  if (f.interp() != Interp::Cubic) {
    std::size_t j = 0;
    double smax = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const double s = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
      if (s > smax) { smax = s; j = i; }
    }
    return 0.5 * (x[j] + x[j + 1]);
  }
  // Spline slope is piecewise quadratic; its maxima lie at knots or where the (piecewise linear)
  // second derivative falls through zero inside a segment.
  const std::vector<double> d2 = naturalSplineSecondDerivatives(x, y);
  std::vector<double> cand(x.begin(), x.end());
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (d2[i] > 0 && d2[i + 1] < 0) cand.push_back(x[i] + (x[i + 1] - x[i]) * d2[i] / (d2[i] - d2[i + 1]));
  return *std::max_element(cand.begin(), cand.end(),
                           [&](double a, double b) { return f.derivative(a) < f.derivative(b); });
}

double triggerTime(const ReferenceTrajectory& tr, WindTrigger trig, const SyntheticSpec& s, WindPlane plane,
                   double sign) {
  auto crossing = [&](double mach) {
    const double t = firstCrossing(tr.Mach, mach);
    if (std::isnan(t))
      throw std::invalid_argument("reference trajectory never reaches Mach " + std::to_string(mach).substr(0, 3) +
                                  " (max " + std::to_string(*std::max_element(tr.Mach.y().begin(), tr.Mach.y().end())) +
                                  ")");
    return t;
  };
  switch (trig) {
    case WindTrigger::Mach1: return crossing(1.0);
    case WindTrigger::Mach2: return crossing(2.0);
    case WindTrigger::MaxQ: return argMax(tr.q);
    case WindTrigger::MaxQdot: return argMaxSlope(tr.q);
    case WindTrigger::MaxQAlpha: break;
  }
  // q |alpha_w| with the envelope speed plus gust at the vehicle's altitude: knot scan, then a
  // golden-section refinement between the neighbouring knots.
  auto qAlpha = [&](double t) {
    const double w = sign * (s.envelope(tr.altitude(t)) + s.gust.amplitude), V = tr.V(t);
    const double a = plane == WindPlane::Pitch ? alphaWPitch(w, V, tr.chi_c(t)) : alphaWYaw(w, V);
    return tr.q(t) * std::fabs(a);
  };
  const auto& t = tr.q.x();
  std::size_t k = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (qAlpha(t[i]) > qAlpha(t[k])) k = i;
  double a = t[k > 0 ? k - 1 : 0], b = t[std::min(k + 1, t.size() - 1)];
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  while (b - a > 1e-9 * std::max(1.0, std::fabs(b))) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (qAlpha(c) >= qAlpha(d)) b = d; else a = c;
  }
  return 0.5 * (a + b);
}

double alphaWPitch(double V_w, double V, double chi_c) {
  return std::atan2(V_w * std::cos(chi_c), V - V_w * std::sin(chi_c));
}

double alphaWYaw(double V_w, double V) { return std::atan2(V_w, V); }

WindExcitation::WindExcitation(WindProfile profile, ReferenceTrajectory traj, WindPlane plane, double azimuth_deg,
                               double sign)
    : profile_(std::move(profile)), traj_(std::move(traj)), plane_(plane), azimuth_deg_(azimuth_deg), sign_(sign) {
  if (sign_ != 1.0 && sign_ != -1.0) throw std::invalid_argument("wind sign must be +1 or -1");
  if (profile_.hasDirection() && !std::isfinite(azimuth_deg_))
    throw std::invalid_argument("wind profile '" + profile_.label + "' has directions: the flight azimuth is required");
  if (traj_.altitude.empty()) throw std::invalid_argument("wind: empty reference trajectory");
}

double WindExcitation::windComponent(double h) const {
  // "+ 0.0" turns the -0 of a calm layer with sign -1 into +0.
  if (!profile_.hasDirection()) return sign_ * profile_.speed(h) + 0.0;
  const WindComponents c = projectWind(profile_.speed(h), profile_.direction_from(h), azimuth_deg_);
  return sign_ * (plane_ == WindPlane::Pitch ? c.downrange : c.crossrange) + 0.0;
}

double WindExcitation::alphaW(double t) const {
  const double V_w = windComponent(traj_.altitude(t)), V = traj_.V(t);
  return plane_ == WindPlane::Pitch ? alphaWPitch(V_w, V, traj_.chi_c(t)) : alphaWYaw(V_w, V);
}

std::vector<double> WindExcitation::breakpoints() const {
  const auto& hb = profile_.h_breaks;
  const Table1D& h = traj_.altitude;
  const auto& t = h.x();
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double lo = std::min(h.y()[i], h.y()[i + 1]), hi = std::max(h.y()[i], h.y()[i + 1]);
    if (lo == hi) continue;
    for (auto it = std::lower_bound(hb.begin(), hb.end(), lo); it != hb.end() && *it <= hi; ++it) {
      const double level = *it;
      out.push_back(bisect([&](double s) { return h(s) - level; }, t[i], t[i + 1]));
    }
  }
  sortUnique(out, 1e-9);
  return out;
}

Table1D WindExcitation::alphaWTable(const std::vector<double>& times) const {
  if (times.empty()) throw std::invalid_argument("alpha_w table: no times");
  if (long i = firstNonIncreasing(times); i >= 0)
    throw std::invalid_argument("alpha_w table: times not strictly increasing at " + std::to_string(i + 1));
  std::vector<double> knots = times;
  for (double tb : breakpoints())
    if (tb > times.front() && tb < times.back()) knots.push_back(tb);
  sortUnique(knots, 1e-9);
  std::vector<double> a(knots.size());
  for (std::size_t i = 0; i < knots.size(); ++i) a[i] = alphaW(knots[i]);
  return Table1D(knots, a);
}

// ---- A wind case ------------------------------------------------------------------------------------------

namespace {

template <class E>
E parseName(const WindNames<E>& names, const std::string& s, const char* what) {
  std::string list;
  for (const auto& [n, e] : names) {
    if (s == n) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + s + "' (" + list + ")");
}

template <class E>
std::string nameOf(const WindNames<E>& names, E e) {
  for (const auto& [n, v] : names)
    if (v == e) return n;
  return "?";
}

}  // namespace

const WindNames<WindKind>& windKindNames() {
  static const WindNames<WindKind> n{{"none", WindKind::None},
                                     {"synthetic", WindKind::Synthetic},
                                     {"reversed_shear", WindKind::ReversedShear},
                                     {"measured", WindKind::Measured}};
  return n;
}
const WindNames<WindTrigger>& windTriggerNames() {
  static const WindNames<WindTrigger> n{{"mach1", WindTrigger::Mach1},
                                        {"max_qalpha", WindTrigger::MaxQAlpha},
                                        {"max_q", WindTrigger::MaxQ},
                                        {"max_qdot", WindTrigger::MaxQdot},
                                        {"mach2", WindTrigger::Mach2}};
  return n;
}
const WindNames<WindPlane>& windPlaneNames() {
  static const WindNames<WindPlane> n{{"pitch", WindPlane::Pitch}, {"yaw", WindPlane::Yaw}};
  return n;
}

WindKind parseWindKind(const std::string& s) { return parseName(windKindNames(), s, kWindKindNoun); }
WindTrigger parseWindTrigger(const std::string& s) { return parseName(windTriggerNames(), s, kWindTriggerNoun); }
WindPlane parseWindPlane(const std::string& s) { return parseName(windPlaneNames(), s, kWindPlaneNoun); }
std::string toString(WindKind k) { return nameOf(windKindNames(), k); }
std::string toString(WindTrigger t) { return nameOf(windTriggerNames(), t); }
std::string toString(WindPlane p) { return nameOf(windPlaneNames(), p); }

WindSetup buildWindSetup(const WindSpec& c, const ReferenceTrajectory* traj) {
  WindSetup s;
  if (c.kind == WindKind::None) {
    s.profile = calmProfile();
    s.description = "no wind";
    return s;
  }
  if (c.kind == WindKind::Measured) {
    s.profile = c.measured;
    s.description = "measured profile " + c.source + ", azimuth " + std::to_string(c.azimuth_deg) + " deg";
    return s;
  }
  std::string where;
  if (std::isfinite(c.h_ref)) {
    s.h_ref = c.h_ref;
    where = "h_ref given";
  } else {
    if (!traj) throw std::invalid_argument("a " + toString(c.kind) + " wind needs a reference trajectory or h_ref");
    s.t_ref = triggerTime(*traj, c.trigger, c.synthetic, c.plane, c.sign);
    s.h_ref = traj->altitude(s.t_ref);
    where = "trigger " + toString(c.trigger) + " at t = " + std::to_string(s.t_ref) + " s";
  }
  try {
    s.profile = c.kind == WindKind::Synthetic ? syntheticProfile(c.synthetic, s.h_ref)
                                              : reversedShearProfile(c.synthetic, s.h_ref);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(c.source + ": " + e.what());
  }
  s.placeholder = c.placeholder;
  s.description = toString(c.kind) + " profile " + c.source + ", envelope " + c.envelope + ", h_ref = " +
                  std::to_string(s.h_ref) + " m (" + where + ")" + (c.placeholder ? ", PLACEHOLDER DATA" : "");
  return s;
}

WindExcitation makeWindExcitation(const WindSpec& spec, const WindSetup& s, const ReferenceTrajectory& traj) {
  return WindExcitation(s.profile, traj, spec.plane, spec.azimuth_deg, spec.sign);
}

}  // namespace lvsim
