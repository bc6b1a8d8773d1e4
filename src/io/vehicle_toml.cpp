#include "lvsim/io/vehicle_toml.hpp"

#include <algorithm>

#include "lvsim/io/input_limits.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

void requirePositive(const TomlSection& s, const std::string& key, const TimeTable& tt) {
  const auto& y = tt.table.y();
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!(y[i] > 0)) s.fail(key, "must be positive (entry " + std::to_string(i + 1) + " is " + std::to_string(y[i]) + ")");
}

void requireNonNegative(const TomlSection& s, const std::string& key, const TimeTable& tt) {
  const auto& y = tt.table.y();
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] < 0) s.fail(key, "must not be negative (entry " + std::to_string(i + 1) + ")");
}

double positiveQuantity(const TomlSection& s, const std::string& key, Kind kind) {
  const double v = s.quantity(key, kind);
  if (!(v > 0)) s.fail(key, "must be positive");
  return v;
}

std::vector<double> readNodes(const TomlSection& root) {
  std::vector<double> nodes;
  if (root.has("nodes") && root.isTable("nodes")) {
    const TomlSection n = root.section("nodes");
    const double from = n.number("from"), to = n.number("to"), step = n.number("step");
    if (!(step > 0) || !(to > from)) n.fail("step", "need step > 0 and to > from");
    const double span = std::floor((to - from) / step + 1e-9);
    if (!(span < kMaxTimeNodes))
      n.fail("step", "gives " + formatNumber(span + 1, 6) + " time nodes (limit " +
                         std::to_string(kMaxTimeNodes) + ")");
    const long count = static_cast<long>(span);
    for (long i = 0; i <= count; ++i) nodes.push_back(from + i * step);
    if (nodes.back() < to - 1e-9) nodes.push_back(to);
    if (n.has("extra")) {
      for (double x : n.numbers("extra")) nodes.push_back(x);
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
                  nodes.end());
    }
    n.finish();
  } else {
    nodes = root.numbers("nodes");
  }
  if (nodes.empty()) root.fail("nodes", "no time nodes");
  if (static_cast<long>(nodes.size()) > kMaxTimeNodes)
    root.fail("nodes", std::to_string(nodes.size()) + " time nodes (limit " + std::to_string(kMaxTimeNodes) + ")");
  if (long i = firstNonIncreasing(nodes); i >= 0)
    root.fail("nodes", "not strictly increasing at entry " + std::to_string(i + 1));
  return nodes;
}

void readTables(const TomlSection& s, VehicleDescription& v) {
  enum Sign { Any, NonNegative, Positive };
  struct Entry { const char* key; Kind kind; TimeTable VehicleDescription::*member; Sign sign; };
  using VD = VehicleDescription;
  const Entry entries[] = {
      {"F", Kind::Force, &VD::F, NonNegative},      {"F_c", Kind::Force, &VD::F_c, NonNegative},
      {"D", Kind::Force, &VD::D, Any},              {"m", Kind::Mass, &VD::m, Positive},
      {"I", Kind::Inertia, &VD::I, Positive},       {"x_cg", Kind::Length, &VD::x_cg, Any},
      {"q", Kind::Pressure, &VD::q, NonNegative},   {"V", Kind::Speed, &VD::V, NonNegative},
      {"mach", Kind::Dimensionless, &VD::mach, NonNegative},
      {"altitude", Kind::Length, &VD::altitude, Any}, {"chi_c", Kind::Angle, &VD::chi_c, Any}};
  for (const Entry& e : entries) {
    v.*e.member = s.timeTable(e.key, e.kind);
    if (e.sign == Positive) requirePositive(s, e.key, v.*e.member);
    if (e.sign == NonNegative) requireNonNegative(s, e.key, v.*e.member);
  }
  s.finish();
}

void readEngines(const TomlSection& s, EngineSpec& e) {
  e.n_E = static_cast<int>(s.integer("n_E", 1, 64));
  e.m_E = positiveQuantity(s, "m_E", Kind::Mass);
  e.l_E = s.quantity("l_E", Kind::Length);
  e.I_E = positiveQuantity(s, "I_E", Kind::Inertia);
  e.x_E = s.quantity("x_E", Kind::Length);
  e.zeta_E = s.quantity("zeta_E", Kind::Dimensionless);
  e.omega_E = positiveQuantity(s, "omega_E", Kind::Frequency);
  if (e.I_E < e.m_E * e.l_E * e.l_E)
    s.fail("I_E", "inertia about the gimbal must be at least m_E l_E^2 (" + std::to_string(e.m_E * e.l_E * e.l_E) + " kg m^2)");
  if (e.zeta_E < 0) s.fail("zeta_E", "must not be negative");
  e.provenance = s.provenance();
  s.finish();
}

Tank readTank(const TomlSection& s) {
  Tank t;
  t.name = s.string("name");
  t.radius = positiveQuantity(s, "radius", Kind::Length);
  t.bottom = s.quantity("bottom", Kind::Length);
  t.length = positiveQuantity(s, "length", Kind::Length);
  t.density = positiveQuantity(s, "density", Kind::Density);
  t.liquid_mass = s.timeTable("liquid_mass", Kind::Mass);
  requireNonNegative(s, "liquid_mass", t.liquid_mass);
  const double capacity = t.density * M_PI * t.radius * t.radius * t.length;
  const auto& y = t.liquid_mass.table.y();
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] > capacity * (1 + 1e-9))
      s.fail("liquid_mass", "tank overfull: entry " + std::to_string(i + 1) + " holds " + std::to_string(y[i]) +
                                " kg, the cylinder holds " + std::to_string(capacity) + " kg");
  s.finish();
  return t;
}

SloshSpec readSlosh(const TomlSection& s, const std::vector<Tank>& tanks) {
  SloshSpec sl;
  sl.name = s.string("name");
  const std::string model = s.string("model");
  if (model == "direct") {
    sl.model = SloshSpec::Model::Direct;
    sl.m_s = s.timeTable("m_s", Kind::Mass);
    requireNonNegative(s, "m_s", sl.m_s);
    sl.x_s = s.timeTable("x_s", Kind::Length);
    sl.omega_s = s.timeTable("omega_s", Kind::Frequency);
    requirePositive(s, "omega_s", sl.omega_s);
  } else if (model == "cylinder") {
    sl.model = SloshSpec::Model::Cylinder;
    const std::string name = s.string("tank");
    auto it = std::find_if(tanks.begin(), tanks.end(), [&](const Tank& t) { return t.name == name; });
    if (it == tanks.end()) s.fail("tank", "no [[tanks]] entry named '" + name + "'");
    sl.tank = static_cast<int>(it - tanks.begin());
  } else {
    s.fail("model", "unknown slosh model '" + model + "' (direct, cylinder)");
  }
  sl.zeta_s = s.timeTable("zeta_s", Kind::Dimensionless);
  requireNonNegative(s, "zeta_s", sl.zeta_s);
  s.finish();
  return sl;
}

Distribution readDistribution(const TomlSection& s, Kind kind) {
  Distribution d;
  const std::string xu = s.string("x_units");
  const auto fxu = siFactor(Kind::Length, xu);
  if (!fxu) s.fail("x_units", "unit '" + xu + "' not accepted (" + acceptedUnits(Kind::Length) + ")");
  const std::string u = s.string("units");
  const auto fu = siFactor(kind, u);
  if (!fu) s.fail("units", "unit '" + u + "' not accepted (" + acceptedUnits(kind) + ")");
  d.x = s.numbers("x");
  d.value = s.numbers("value");
  if (d.x.size() != d.value.size())
    s.fail("value", "x and value differ in length (" + std::to_string(d.x.size()) + " vs " + std::to_string(d.value.size()) + ")");
  if (d.x.size() < 2) s.fail("x", "need at least 2 stations");
  if (long i = firstNonIncreasing(d.x); i >= 0) s.fail("x", "stations not strictly increasing at entry " + std::to_string(i + 1));
  for (double& x : d.x) x *= *fxu;
  for (std::size_t i = 0; i < d.value.size(); ++i) {
    d.value[i] *= *fu;
    if (!(d.value[i] > 0)) s.fail("value", "must be positive (entry " + std::to_string(i + 1) + ")");
  }
  s.finish();
  return d;
}

Vec3 readVec3(const TomlSection& s, const std::string& key, double factor = 1.0) {
  const std::vector<double> v = s.numbers(key);
  if (v.size() != 3) s.fail(key, "expected 3 values (one per mode), got " + std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]) * factor;
}

void readBending(const TomlSection& s, BendingSpec& b) {
  const std::string model = s.string("model");
  b.provenance = s.provenance();
  if (model == "beam") {
    b.model = BendingSpec::Model::Beam;
    b.elements = static_cast<int>(s.integer("elements", 4, kMaxBeamElements));
    b.zeta_b = readVec3(s, "zeta_b");
    b.mu_dry = readDistribution(s.section("mu_dry"), Kind::MassPerLength);
    b.EI = readDistribution(s.section("EI"), Kind::Stiffness);
    if (s.has("lumped"))
      for (const TomlSection& l : s.sections("lumped")) {
        LumpedMassSpec lm{l.string("name"), l.quantity("x", Kind::Length), positiveQuantity(l, "mass", Kind::Mass),
                      l.quantity("inertia", Kind::Inertia)};
        if (lm.inertia < 0) l.fail("inertia", "must not be negative");
        l.finish();
        b.lumped.push_back(lm);
      }
  } else if (model == "direct") {
    b.model = BendingSpec::Model::Direct;
    const std::string su = s.string("stations_units");
    const auto fs = siFactor(Kind::Length, su);
    if (!fs) s.fail("stations_units", "unit '" + su + "' not accepted (" + acceptedUnits(Kind::Length) + ")");
    b.stations = s.numbers("stations");
    for (double& x : b.stations) x *= *fs;
    if (b.stations.size() < 2) s.fail("stations", "need at least 2 stations");
    if (long i = firstNonIncreasing(b.stations); i >= 0)
      s.fail("stations", "not strictly increasing at entry " + std::to_string(i + 1));
    for (const TomlSection& n : s.sections("node")) {
      ModeSetNode m;
      m.t = n.number("t");
      m.omega_b = readVec3(n, "omega_b");
      m.zeta_b = readVec3(n, "zeta_b");
      m.T = readVec3(n, "T");
      for (int i = 0; i < 3; ++i) {
        if (!(m.omega_b(i) > 0)) n.fail("omega_b", "must be positive");
        if (!(m.T(i) > 0)) n.fail("T", "generalized mass must be positive");
        const std::string yi = "Y" + std::to_string(i + 1), ypi = "Yp" + std::to_string(i + 1);
        m.Y[i] = n.numbers(yi);
        m.Yp[i] = n.numbers(ypi);
        if (m.Y[i].size() != b.stations.size()) n.fail(yi, "length differs from stations");
        if (m.Yp[i].size() != b.stations.size()) n.fail(ypi, "length differs from stations");
        for (double& y : m.Yp[i]) y /= *fs;  // slopes per station unit
      }
      if (!b.nodes.empty() && !(m.t > b.nodes.back().t)) n.fail("t", "node times not strictly increasing");
      n.finish();
      b.nodes.push_back(std::move(m));
    }
  } else {
    s.fail("model", "unknown bending model '" + model + "' (beam, direct)");
  }
  s.finish();
}

void readAero(const TomlSection& s, AeroSpec& a) {
  a.S_A = positiveQuantity(s, "S_A", Kind::Area);
  a.provenance = s.provenance();
  const std::string model = s.string("model");
  if (model == "point") {
    a.model = AeroSpec::Model::Point;
    a.C_Nalpha = s.timeTable("C_Nalpha", Kind::NormalForceGradient);
    a.x_cp = s.timeTable("x_cp", Kind::Length);
  } else if (model == "distribution") {
    a.model = AeroSpec::Model::Distribution;
    a.dist_t = s.numbers("t");
    const auto fx = siFactor(Kind::Length, s.string("x_units"));
    if (!fx) s.fail("x_units", "unit not accepted (" + acceptedUnits(Kind::Length) + ")");
    a.dist_x = s.numbers("x");
    for (double& x : a.dist_x) x *= *fx;
    const auto fu = siFactor(Kind::NormalForceDistribution, s.string("units"));
    if (!fu) s.fail("units", "unit not accepted (" + acceptedUnits(Kind::NormalForceDistribution) + ")");
    if (long i = firstNonIncreasing(a.dist_t); i >= 0) s.fail("t", "not strictly increasing at entry " + std::to_string(i + 1));
    if (long i = firstNonIncreasing(a.dist_x); i >= 0) s.fail("x", "not strictly increasing at entry " + std::to_string(i + 1));
    a.dCNdx = s.matrix("dCNdx");
    if (a.dCNdx.size() != a.dist_t.size()) s.fail("dCNdx", "need one row per entry of t");
    for (auto& row : a.dCNdx) {
      if (row.size() != a.dist_x.size()) s.fail("dCNdx", "each row needs one value per entry of x");
      for (double& v : row) v *= *fu;
    }
  } else {
    s.fail("model", "unknown aero model '" + model + "' (point, distribution)");
  }
  s.finish();
}

void readBendingMoment(const TomlSection& s, BendingMomentSpec& bm, const BendingSpec& bending) {
  bm.station = s.quantity("station", Kind::Length);
  const std::string model = s.string("model");
  if (model == "computed") {
    bm.model = BendingMomentSpec::Model::Computed;
    if (bending.model != BendingSpec::Model::Beam)
      s.fail("model", "\"computed\" needs the mass distribution of bending.model = \"beam\"");
  } else if (model == "direct") {
    bm.model = BendingMomentSpec::Model::Direct;
    bm.Mp_alpha = s.timeTable("Mp_alpha", Kind::MomentPerAngle);
    bm.Mp_beta = s.timeTable("Mp_beta", Kind::MomentPerAngle);
    for (int i = 0; i < 3; ++i) bm.Mp_eta[i] = s.timeTable("Mp_eta" + std::to_string(i + 1), Kind::MomentPerAccel);
  } else {
    s.fail("model", "unknown bending-moment model '" + model + "' (computed, direct)");
  }
  s.finish();
}

}  // namespace

VehicleDescription readVehicleToml(const std::string& file) {
  const toml::table doc = parseTomlFile(file);
  const TomlSection root(doc, file, "");
  VehicleDescription v;
  v.source_file = file;
  v.name = root.string("name");
  v.nodes = readNodes(root);
  readTables(root.section("tables"), v);
  readEngines(root.section("engines"), v.engines);
  if (root.has("tanks"))
    for (const TomlSection& t : root.sections("tanks")) v.tanks.push_back(readTank(t));
  const std::vector<TomlSection> slosh = root.sections("slosh");
  if (slosh.size() != 3) root.fail("slosh", "need exactly 3 [[slosh]] entries, got " + std::to_string(slosh.size()));
  for (int j = 0; j < 3; ++j) v.slosh[j] = readSlosh(slosh[j], v.tanks);
  readBending(root.section("bending"), v.bending);
  readAero(root.section("aero"), v.aero);
  const TomlSection sensors = root.section("sensors");
  v.x_a = sensors.quantity("x_a", Kind::Length);
  v.x_G = sensors.quantity("x_G", Kind::Length);
  v.x_RG = sensors.quantity("x_RG", Kind::Length);
  sensors.finish();
  readBendingMoment(root.section("bending_moment"), v.bending_moment, v.bending);
  root.finish();
  return v;
}

}  // namespace lvsim
