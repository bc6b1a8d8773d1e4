// libFuzzer harness: the wind files - the synthetic / reversed-shear data file (every envelope,
// built into a profile at a fixed reference altitude) and the [wind] table of a case file.
#include "fuzz/fuzz_input.hpp"
#include "lvsim/io/wind_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lvsim::fuzz::writeInput(data, size, "wind.toml");
  using namespace lvsim;
  fuzz::expectOnlyInputErrors([&] {
    const SyntheticWindData d = readSyntheticWindFile(path);
    for (const auto& [name, table] : d.envelopes) {
      const SyntheticSpec spec = d.spec(name);
      syntheticProfile(spec, 10000.0);
      reversedShearProfile(spec, 10000.0);
    }
  });
  fuzz::expectOnlyInputErrors([&] {
    toml::table root;
    try {
      root = toml::parse_file(path);
    } catch (const toml::parse_error&) {
      return;
    }
    if (const toml::table* w = root["wind"].as_table()) {
      const WindCase c = parseWindCase(*w, path);
      if (c.kind == "measured") buildWindSetup(readWindSpec(c), nullptr);
    }
  });
  return 0;
}
