// libFuzzer harness: the vehicle reader (TOML, units, inline and CSV tables) and, for small
// vehicles, the Data Program on what it accepted (a value the reader lets through must not make
// a coefficient inf or NaN: runDataProgram reports that as std::domain_error).
#include "fuzz/fuzz_input.hpp"
#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lvsim::fuzz::writeInput(data, size, "vehicle.toml");
  lvsim::fuzz::expectOnlyInputErrors([&] {
    const lvsim::VehicleDescription v = lvsim::readVehicleToml(path);
    const bool small = v.nodes.size() <= 3 && (v.bending.model != lvsim::BendingSpec::Model::Beam || v.bending.elements <= 24);
    if (small) lvsim::runDataProgram(v, lvsim::Variant::Resolved);
  });
  return 0;
}
