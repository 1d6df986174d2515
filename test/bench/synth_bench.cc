// Speed of one Theorem 1 solve and one BRL solve for the quarter car (Eqs. 3, 5; α = 21, β = 42).
// Run with --benchmark_repetitions=5 for medians; counters report Ipopt iterations.
#include <benchmark/benchmark.h>

#include "../synth/quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace {
using namespace tausynth::synth;

void BM_BrlQuarterCar(benchmark::State& state) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  int iters = 0;
  for (auto _ : state) {
    const DesignResult r = Design(p, Method::kBrl, 11.0, 0.0, o);
    iters = r.summary.total_ipopt_iterations;
    benchmark::DoNotOptimize(r.certified);
  }
  state.counters["ipopt_iterations"] = iters;
}
BENCHMARK(BM_BrlQuarterCar)->Unit(benchmark::kMillisecond);

void BM_Theorem1QuarterCar(benchmark::State& state) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.brl_seed = false;
  o.seed_gains.push_back(testing::ControllerI());
  int iters = 0;
  bool certified = false;
  for (auto _ : state) {
    const DesignResult r = Design(p, Method::kTheorem1, 11.0, 0.026, o);
    iters = r.summary.total_ipopt_iterations;
    certified = r.certified;
  }
  state.counters["ipopt_iterations"] = iters;
  state.counters["certified"] = certified;
}
BENCHMARK(BM_Theorem1QuarterCar)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
