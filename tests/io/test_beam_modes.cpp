// The Data Program's beam models of the small test vehicle (structure plus liquid columns, at
// every node): the shift-invert Lanczos modes equal a dense long-double decomposition to 1e-12
// (tests/support/dense_modes.hpp). The reference vehicle's: tests/io/test_saturn_v.cpp.
#include <gtest/gtest.h>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"
#include "support/dense_modes.hpp"

using namespace lvsim;

TEST(BeamModes, SmallVehicleLanczosModesEqualDenseLongDoubleModes) {
  const VehicleDescription v = readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/tests/data/vehicle_small.toml");
  ASSERT_TRUE(v.bending.model == BendingSpec::Model::Beam);
  for (double t : v.nodes)
    test::expectModesMatchDenseLongDouble(beamModelAt(v, t), v.bending.elements, "t = " + std::to_string(t));
}
