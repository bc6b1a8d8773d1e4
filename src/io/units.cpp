#include "lvsim/io/units.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace lvsim {

namespace {

constexpr double kG0 = 9.80665;         // m/s^2, standard gravity (kgf)
constexpr double kLbm = 0.45359237;     // kg
constexpr double kFt = 0.3048;          // m
constexpr double kLbf = kLbm * kG0;     // N
constexpr double kDeg = M_PI / 180.0;

using UnitList = std::vector<std::pair<const char*, double>>;

const UnitList& units(Kind kind) {
  static const UnitList force{{"N", 1}, {"kN", 1e3}, {"MN", 1e6}, {"lbf", kLbf}};
  static const UnitList mass{{"kg", 1}, {"t", 1e3}, {"lb", kLbm}};
  static const UnitList inertia{{"kg m^2", 1}, {"slug ft^2", kLbf / kFt * kFt * kFt}};
  static const UnitList length{{"m", 1}, {"km", 1e3}, {"ft", kFt}, {"in", 0.0254}};
  static const UnitList pressure{{"Pa", 1}, {"kPa", 1e3}, {"lbf/ft^2", kLbf / (kFt * kFt)}};
  static const UnitList speed{{"m/s", 1}, {"km/s", 1e3}, {"ft/s", kFt}};
  static const UnitList angle{{"rad", 1}, {"deg", kDeg}};
  static const UnitList frequency{{"rad/s", 1}, {"Hz", 2 * M_PI}};
  static const UnitList one{{"1", 1}};
  static const UnitList density{{"kg/m^3", 1}};
  static const UnitList area{{"m^2", 1}, {"ft^2", kFt * kFt}};
  static const UnitList cna{{"1/rad", 1}, {"1/deg", 1 / kDeg}};
  static const UnitList cnad{{"1/(rad m)", 1}, {"1/(deg m)", 1 / kDeg}};
  static const UnitList mpl{{"kg/m", 1}};
  static const UnitList ei{{"N m^2", 1}};
  static const UnitList mpa{{"N m/rad", 1}, {"kgf m/rad", kG0}};
  static const UnitList mpe{{"kg m", 1}, {"kgf s^2", kG0}};
  static const UnitList time{{"s", 1}};
  switch (kind) {
    case Kind::Force: return force;
    case Kind::Mass: return mass;
    case Kind::Inertia: return inertia;
    case Kind::Length: return length;
    case Kind::Pressure: return pressure;
    case Kind::Speed: return speed;
    case Kind::Angle: return angle;
    case Kind::Frequency: return frequency;
    case Kind::Dimensionless: return one;
    case Kind::Density: return density;
    case Kind::Area: return area;
    case Kind::NormalForceGradient: return cna;
    case Kind::NormalForceDistribution: return cnad;
    case Kind::MassPerLength: return mpl;
    case Kind::Stiffness: return ei;
    case Kind::MomentPerAngle: return mpa;
    case Kind::MomentPerAccel: return mpe;
    case Kind::Time: return time;
  }
  return one;
}

}  // namespace

std::optional<double> siFactor(Kind kind, const std::string& unit) {
  for (const auto& [name, f] : units(kind))
    if (unit == name) return f;
  return std::nullopt;
}

std::string acceptedUnits(Kind kind) {
  std::string s;
  for (const auto& [name, f] : units(kind)) s += (s.empty() ? "" : ", ") + std::string("\"") + name + "\"";
  return s;
}

const char* siUnit(Kind kind) { return units(kind).front().first; }

}  // namespace lvsim
