#pragma once
// Unit strings accepted in input files, per quantity kind, and their factors to SI.
#include <optional>
#include <string>

namespace lvsim {

enum class Kind {
  Force, Mass, Inertia, Length, Pressure, Speed, Angle, Frequency, Dimensionless, Density, Area,
  NormalForceGradient, NormalForceDistribution, MassPerLength, Stiffness, MomentPerAngle, MomentPerAccel,
  Time
};

// Factor f with value_SI = f * value (std::nullopt if the unit is not accepted for the kind).
std::optional<double> siFactor(Kind kind, const std::string& unit);
// The accepted units of a kind, comma-separated (for error messages).
std::string acceptedUnits(Kind kind);
// The SI symbol of a kind (as written into output files).
const char* siUnit(Kind kind);

}  // namespace lvsim
