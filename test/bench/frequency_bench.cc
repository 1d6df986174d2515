// Frequency-domain validation of the quarter car: delay margin (both crossing finders), the
// rightmost roots, and the H∞ norm over a 20-point τ grid, for the paper's Controller I.

#include <benchmark/benchmark.h>

#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/hinf_norm.h"
#include "tausynth/sim/quarter_car.h"

namespace {

using namespace tausynth::sim;

Eigen::MatrixXd ControllerI() { return PaperControllerI(); }

void BM_DelayMarginSweep(benchmark::State& state) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  const Eigen::MatrixXd K = ControllerI();
  DelayMarginOptions o;
  o.tau_max_s = 0.3;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeDelayMargin(g, K, o).delay_margin_s);
}
BENCHMARK(BM_DelayMarginSweep)->Unit(benchmark::kMillisecond);

void BM_DelayMarginKronecker(benchmark::State& state) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  const Eigen::MatrixXd K = ControllerI();
  DelayMarginOptions o;
  o.tau_max_s = 0.3;
  o.method = CrossingMethod::kKronecker;
  for (auto _ : state) benchmark::DoNotOptimize(ComputeDelayMargin(g, K, o).delay_margin_s);
}
BENCHMARK(BM_DelayMarginKronecker)->Unit(benchmark::kMillisecond);

void BM_RightmostRoots(benchmark::State& state) {
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  const Eigen::MatrixXd K = ControllerI();
  for (auto _ : state) benchmark::DoNotOptimize(RightmostRoots(g, K, 0.1).spectral_abscissa);
}
BENCHMARK(BM_RightmostRoots)->Unit(benchmark::kMillisecond);

void BM_HinfNormOverTwentyDelays(benchmark::State& state) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const Eigen::MatrixXd K = ControllerI();
  for (auto _ : state) benchmark::DoNotOptimize(HinfNormOverDelays(g, z, K, 0.14, 20).max_norm);
}
BENCHMARK(BM_HinfNormOverTwentyDelays)->Unit(benchmark::kMillisecond);

void BM_HamiltonianDelayFree(benchmark::State& state) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const Eigen::MatrixXd K = ControllerI();
  for (auto _ : state) benchmark::DoNotOptimize(DelayFreeHinfNormHamiltonian(g, z, K).norm);
}
BENCHMARK(BM_HamiltonianDelayFree)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
