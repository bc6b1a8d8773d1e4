// The Data Program of the reference vehicle (configs/saturn_v_as506.toml, every node), in process:
// the vehicle read once outside the timing, then runDataProgram on 1 and 2 threads. CPU time is
// the figure of issue 9 (<= 0.25 s on one thread); with 2 threads the process CPU is the sum over
// both, the real time the wall clock. Run: build/bench_data_program --benchmark_repetitions=5.
#include <benchmark/benchmark.h>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/data_program.hpp"

using namespace lvsim;

namespace {

void BM_DataProgramReferenceVehicle(benchmark::State& state) {
  const VehicleDescription v = readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml");
  DataProgramOptions o;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const DataProgramResult r = runDataProgram(v, Variant::Resolved, o);
    benchmark::DoNotOptimize(r.coefficients.data());
  }
  state.counters["nodes"] = static_cast<double>(v.nodes.size());
}

}  // namespace

BENCHMARK(BM_DataProgramReferenceVehicle)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
