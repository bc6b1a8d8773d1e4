#include "lvsim/io/linear_output.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>

#include "lvsim/io/h5file.hpp"

namespace lvsim {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kG = "linear";

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::vector<std::int32_t> codes(std::size_t n) {
  std::vector<std::int32_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

void checkTable(const std::string& path, const LinearTable& lt) {
  if (lt.points.empty()) throw OutputError(path, "", "no linearization points");
  for (const FrozenResponse& p : lt.points)
    if (p.L.size() != lt.omega.size() || p.f.closed.size() != lt.state_names.size() ||
        p.f.open.size() != lt.state_names.size())
      throw OutputError(path, "/" + kG, "a point does not match the grid or the state count");
}

// A (time, other) float64 dataset from f(point, column) for column < n (NaN where f gives none).
void write2(H5Writer& w, const LinearTable& lt, const std::string& name, const std::string& dim, std::size_t n,
            const std::function<double(const FrozenResponse&, std::size_t)>& f, const std::string& units,
            const std::string& long_name) {
  std::vector<double> data;
  for (const FrozenResponse& p : lt.points)
    for (std::size_t j = 0; j < n; ++j) data.push_back(f(p, j));
  w.write2D(kG, name, {"time", dim}, data, units, long_name);
}

void writeSeries(H5Writer& w, const LinearTable& lt, const std::string& name, const std::function<double(const FrozenResponse&)>& f,
                 const std::string& units, const std::string& long_name) {
  std::vector<double> v;
  for (const FrozenResponse& p : lt.points) v.push_back(f(p));
  w.writeSeries(kG, name, "time", v, units, long_name);
}

void writeScales(H5Writer& w, const LinearTable& lt, std::size_t n_cross) {
  std::vector<double> t;
  for (const FrozenResponse& p : lt.points) t.push_back(p.f.trim.t);
  w.writeScale(kG, "time", t, "s", "frozen flight time");
  w.writeScale(kG, "omega", lt.omega, "rad/s", "frequency of the loop response (log grid, dense near lightly damped poles)");
  w.writeScale(kG, "eigen", codes(lt.state_names.size()), "1", "eigenvalue index (sorted by mode group, |lambda|, -Im)");
  w.writeScale(kG, "crossing", codes(n_cross), "1", "crossing index (increasing omega; NaN-padded)");
  w.writeScale(kG, "state", codes(lt.state_names.size()), "1", "state index");
  w.setStringAttr(kG + "/state", "state_names", joined(lt.state_names));
  w.setStringAttr(kG + "/state", "state_units", joined(lt.state_units));
  w.writeScale(kG, "flex_mode", codes(6), "1", "bending_1..3, slosh_1..3");
  w.setStringAttr(kG + "/flex_mode", "flex_names", "bending_1 bending_2 bending_3 slosh_1 slosh_2 slosh_3");
}

void writeResponse(H5Writer& w, const LinearTable& lt) {
  const std::size_t nw = lt.omega.size();
  write2(w, lt, "L_real", "omega", nw, [](const FrozenResponse& p, std::size_t j) { return p.L[j].real(); }, "1",
         "Re L(j omega), loop broken at beta_c, negative feedback (closed loop: 1 + L = 0)");
  write2(w, lt, "L_imag", "omega", nw, [](const FrozenResponse& p, std::size_t j) { return p.L[j].imag(); }, "1",
         "Im L(j omega)");
  write2(w, lt, "gain_dB", "omega", nw, [](const FrozenResponse& p, std::size_t j) { return 20 * std::log10(std::abs(p.L[j])); },
         "dB", "20 log10 |L(j omega)|");
  write2(w, lt, "phase_deg", "omega", nw, [](const FrozenResponse& p, std::size_t j) { return std::arg(p.L[j]) * 180 / M_PI; },
         "deg", "arg L(j omega) in (-180, 180]");
}

void writeModes(H5Writer& w, const LinearTable& lt, const std::string& pre, bool closed) {
  const std::size_t n = lt.state_names.size();
  const std::string which = closed ? "closed-loop" : "open-loop (broken at beta_c)";
  auto modes = [closed](const FrozenResponse& p) -> const std::vector<Eigenmode>& { return closed ? p.f.closed : p.f.open; };
  write2(w, lt, pre + "_real", "eigen", n, [&](const FrozenResponse& p, std::size_t j) { return modes(p)[j].lambda.real(); },
         "1/s", "Re lambda, " + which);
  write2(w, lt, pre + "_imag", "eigen", n, [&](const FrozenResponse& p, std::size_t j) { return modes(p)[j].lambda.imag(); },
         "rad/s", "Im lambda, " + which);
  write2(w, lt, pre + "_omega", "eigen", n, [&](const FrozenResponse& p, std::size_t j) { return modes(p)[j].omega(); },
         "rad/s", "natural frequency |lambda|, " + which);
  write2(w, lt, pre + "_zeta", "eigen", n, [&](const FrozenResponse& p, std::size_t j) { return modes(p)[j].zeta(); }, "1",
         "damping ratio -Re lambda / |lambda|, " + which);
  write2(w, lt, pre + "_group", "eigen", n,
         [&](const FrozenResponse& p, std::size_t j) { return static_cast<double>(modes(p)[j].group); }, "1",
         "mode group (largest eigenvector energy share, balanced coordinates), " + which);
  w.setInt32ArrayAttr(kG + "/" + pre + "_group", "flag_values", codes(lt.groups.names.size()));
  w.setStringAttr(kG + "/" + pre + "_group", "flag_meanings", joined(lt.groups.names));
  write2(w, lt, pre + "_share", "eigen", n, [&](const FrozenResponse& p, std::size_t j) { return modes(p)[j].share; }, "1",
         "energy share of the eigenvector in its group, " + which);
}

void writeCrossings(H5Writer& w, const LinearTable& lt, std::size_t nc) {
  auto get = [](const std::function<double(const FrozenResponse&, std::size_t)>& f) {
    return [f](const FrozenResponse& p, std::size_t j) { return j < p.crossings.size() ? f(p, j) : kNaN; };
  };
  write2(w, lt, "crossing_omega", "crossing", nc, get([](const FrozenResponse& p, std::size_t j) { return p.crossings[j].w; }),
         "rad/s", "frequency of the crossing");
  write2(w, lt, "crossing_kind", "crossing", nc,
         get([](const FrozenResponse& p, std::size_t j) { return p.crossings[j].kind == CrossingKind::Gain ? 0.0 : 1.0; }), "1",
         "0: gain crossover |L| = 1 (a phase margin), 1: phase crossover arg L = -180 deg (a gain margin)");
  write2(w, lt, "crossing_margin", "crossing", nc, get([](const FrozenResponse& p, std::size_t j) { return p.crossings[j].margin; }),
         "1", "phase margin 180 + arg L (deg, kind 0) or gain margin -20 log10 |L| (dB, kind 1)");
  write2(w, lt, "crossing_class", "crossing", nc,
         get([](const FrozenResponse& p, std::size_t j) { return static_cast<double>(p.classes.of_crossing[j]); }), "1",
         "class of the crossing (docs/linear-analysis.md)");
  const std::vector<std::string>& names = lt.points.front().classes.names;
  w.setInt32ArrayAttr(kG + "/crossing_class", "flag_values", codes(names.size()));
  w.setStringAttr(kG + "/crossing_class", "flag_meanings", joined(names));
}

// The first crossing of class `cls` (NaN if none): its margin or its frequency.
double classed(const FrozenResponse& p, int cls, bool omega) {
  for (std::size_t k = 0; k < p.crossings.size(); ++k)
    if (p.classes.of_crossing[k] == cls) return omega ? p.crossings[k].w : p.crossings[k].margin;
  return kNaN;
}

void writeSummary(H5Writer& w, const LinearTable& lt) {
  writeSeries(w, lt, "gm_aero_low", [](const FrozenResponse& p) { return classed(p, 0, false); }, "dB",
              "low-frequency aerodynamic gain margin (lowest phase crossover below the rigid crossover)");
  writeSeries(w, lt, "pm_rigid", [](const FrozenResponse& p) { return classed(p, 1, false); }, "deg", "rigid-body phase margin");
  writeSeries(w, lt, "omega_rigid", [](const FrozenResponse& p) { return classed(p, 1, true); }, "rad/s",
              "rigid-body gain crossover frequency");
  writeSeries(w, lt, "gm_rigid_high", [](const FrozenResponse& p) { return classed(p, 2, false); }, "dB",
              "high-frequency gain margin (first phase crossover above the rigid crossover, outside the flexible modes)");
  auto maxRe = [](const std::vector<Eigenmode>& m) {
    double r = -std::numeric_limits<double>::infinity();
    for (const Eigenmode& e : m) r = std::max(r, e.lambda.real());
    return r;
  };
  auto unstable = [](const std::vector<Eigenmode>& m, double tol) {
    double n = 0;
    for (const Eigenmode& e : m) n += e.lambda.real() > tol ? 1 : 0;
    return n;
  };
  writeSeries(w, lt, "closed_max_real", [&](const FrozenResponse& p) { return maxRe(p.f.closed); }, "1/s",
              "largest Re lambda of the closed loop");
  writeSeries(w, lt, "closed_unstable", [&](const FrozenResponse& p) { return unstable(p.f.closed, 1e-9); }, "1",
              "closed-loop eigenvalues with Re lambda > 1e-9 1/s");
  writeSeries(w, lt, "open_unstable", [&](const FrozenResponse& p) { return unstable(p.f.open, 1e-9); }, "1",
              "open-loop eigenvalues with Re lambda > 1e-9 1/s");
  writeSeries(w, lt, "trim_mode", [](const FrozenResponse& p) { return static_cast<double>(p.f.trim.mode); }, "1",
              "model mode at the trim (gimbal side + 3 * aero table regime)");
  write2(w, lt, "flex_omega", "flex_mode", 6, [](const FrozenResponse& p, std::size_t j) { return p.flex_omega[j]; }, "rad/s",
         "frequency of the least damped open-loop pole of each bending and slosh group");
  write2(w, lt, "flex_gain_dB", "flex_mode", 6, [](const FrozenResponse& p, std::size_t j) { return p.flex_gain_db[j]; }, "dB",
         "20 log10 |L(j omega)| at that frequency (a gain-stabilized mode's margin is minus this)");
  const std::size_t n = lt.state_names.size();
  write2(w, lt, "b", "state", n, [](const FrozenResponse& p, std::size_t j) { return p.f.lin.loop.B(static_cast<Eigen::Index>(j)); },
         "1", "input vector of beta_c (J = A_ol + b c); units: state unit / rad per s");
  write2(w, lt, "c", "state", n, [](const FrozenResponse& p, std::size_t j) { return -p.f.lin.loop.C(static_cast<Eigen::Index>(j)); },
         "1", "d beta_c / d y; units: rad / state unit");
}

}  // namespace

void writeLinearH5(const std::string& path, const LinearTable& lt, const std::map<std::string, std::string>& config_attrs,
                   const ProvenanceAttrs& prov) {
  checkTable(path, lt);
  std::size_t nc = 1;
  for (const FrozenResponse& p : lt.points) nc = std::max(nc, p.crossings.size());
  H5Writer w(path);
  writeProvenance(w, prov);  // input texts as datasets (io/h5file.hpp)
  w.setStringAttr("/", "trim_kind", toString(lt.spec.kind));
  w.setDoubleAttr("/", "omega_min", lt.omega_min);
  w.setDoubleAttr("/", "omega_max", lt.omega_max);
  w.setIntAttr("/", "points_per_decade", lt.points_per_decade);
  w.setStringAttr("/", "linearization", "analytic Jacobian at the trim; loop broken at beta_c; L = -c (jwI - A_ol)^-1 b by complex LU");
  w.setStringAttr("/", "status", "ok");  // a failed linearization writes no file
  writeScales(w, lt, nc);
  writeResponse(w, lt);
  writeModes(w, lt, "closed", true);
  writeModes(w, lt, "open", false);
  writeCrossings(w, lt, nc);
  writeSummary(w, lt);
  w.group("config");
  for (const auto& [k, v] : config_attrs) w.setStringAttr("config", k, v);
  w.commit();
}

}  // namespace lvsim
