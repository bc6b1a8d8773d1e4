// libFuzzer harness: the case reader (every table, the [wind] table, the aero CSV it names, the
// resource limits). The scratch directory holds vehicle_small.toml, so `vehicle = "vehicle_small.toml"`
// resolves and the reader gets past the file checks.
#include "fuzz/fuzz_input.hpp"
#include "lvsim/io/run_case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lvsim::fuzz::writeInput(data, size, "case.toml");
  lvsim::fuzz::expectOnlyInputErrors([&] {
    const lvsim::RunCase c = lvsim::readRunCase(path);
    lvsim::runCaseAttributes(c);
  });
  return 0;
}
