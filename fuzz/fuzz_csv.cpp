// libFuzzer harness: the CSV readers - the column reader of vehicle tables and aero tables
// (readCsvColumn) and the unit-header readers of measured wind profiles and trajectories - on the
// same input.
#include "fuzz/fuzz_input.hpp"
#include "lvsim/io/toml_section.hpp"
#include "lvsim/io/wind_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lvsim::fuzz::writeInput(data, size, "input.csv");
  using namespace lvsim;
  for (const char* column : {"t", "alpha_deg", "C_N", "x_cp", "value"})
    fuzz::expectOnlyInputErrors([&] { readCsvColumn(path, column); });
  fuzz::expectOnlyInputErrors([&] { readMeasuredWindCsv(path); });
  fuzz::expectOnlyInputErrors([&] { readTrajectoryCsv(path, Interp::Linear); });
  fuzz::expectOnlyInputErrors([&] { readTrajectoryCsv(path, Interp::Cubic); });
  return 0;
}
