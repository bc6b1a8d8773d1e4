#pragma once
// Reads a vehicle description (docs/vehicle-format.md) into the model's VehicleDescription.
#include <string>

#include "lvsim/model/vehicle.hpp"

namespace lvsim {

// Throws InputError (file:line: key: what) on any malformed, missing, unknown or unphysical entry.
VehicleDescription readVehicleToml(const std::string& file);

}  // namespace lvsim
