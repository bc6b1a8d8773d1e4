// Speed of the hot paths (Google Benchmark): the closed-loop right-hand side by LU and by the
// cascade, the cascade coefficients, and one Data Program node. Run: build/bench_model.
#include <benchmark/benchmark.h>

#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/model/closed_loop.hpp"
#include "lvsim/model/data_program.hpp"
#include "../tests/support/closed_loop_vehicle.hpp"

using namespace lvsim;

namespace {

void rhs(benchmark::State& state, AccelMethod accel) {
  test::Case k;
  k.accel = accel;
  ClosedLoopVehicle v = test::makeVehicle(k);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(v.size(), 1e-3), ydot(v.size());
  double t = 0;
  for (auto _ : state) {
    v.rhs(t += 1e-6, y.data(), ydot.data());  // a new time each call: coefficients re-interpolated
    benchmark::DoNotOptimize(ydot.data());
  }
}

void BM_RhsLU(benchmark::State& s) { rhs(s, AccelMethod::LU); }
void BM_RhsCascadeExact(benchmark::State& s) { rhs(s, AccelMethod::CascadeExact); }

void BM_ComputeCascade(benchmark::State& state) {
  const Section2 c = test::synthetic(2e4);
  for (auto _ : state) benchmark::DoNotOptimize(computeCascade(c, false));
}

void BM_DataProgramNode(benchmark::State& state) {
  const VehicleDescription v = readVehicleToml(std::string(LVSIM_SOURCE_DIR) + "/configs/saturn_v_as506.toml");
  for (auto _ : state) benchmark::DoNotOptimize(evaluatePhysicalPoint(v, 83.0));
}

}  // namespace

BENCHMARK(BM_RhsLU);
BENCHMARK(BM_RhsCascadeExact);
BENCHMARK(BM_ComputeCascade);
BENCHMARK(BM_DataProgramNode)->Unit(benchmark::kMillisecond);
