// Speed of the simulator, the Monte Carlo of Tables 1–3 and the exact method.
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
//   BM_SimulatorThroughput: state-steps per second (n x steps / s), one thread; target >= 2e7.
//   BM_PaperTablesMonteCarlo/T: the full 2400 runs of 100 s on T threads; target <= 10 s on 2.
//   BM_PaperTablesExact: all 24 (S_g, τ) cells, open and closed loop; target <= 50 ms.
//   BM_RoadSampler: one period of w at 0.5 ms by FFT, phasor recurrence and direct sums.

#include <algorithm>

#include <benchmark/benchmark.h>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/paper_tables.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/sim/simulator.h"

namespace {

using namespace tausynth;

Eigen::MatrixXd ControllerI() { return sim::PaperControllerI(); }

// Arg: delay in µs. 0 = no delay; 500 = τ < dt (iterated steps); 20000 and 23456 = the fast loop.
void BM_SimulatorThroughput(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::DelayedPlant g = sim::QuarterCarPlant(qp);
  const sim::PlantOutputs o = sim::QuarterCarOutputs(qp).Select({0, 1, 2});
  const double tau = state.range(0) * 1e-6;
  const roads::HarmonicRoad road(roads::HarmonicRoadParams{}, 1);
  const sim::Disturbance w = sim::Disturbance::FromSamples(
      road.SamplePeriod(roads::RoadQuantity::kVelocity, 10000).transpose(), 5e-4, true);
  sim::SimulatorOptions so;
  so.duration_s = 100.0;
  so.store_outputs = false;
  long steps = 0, passes = 0;
  for (auto _ : state) {
    const sim::SimulationResult r = sim::Simulate(g, o, ControllerI(), tau, w, so);
    benchmark::DoNotOptimize(r.metrics.mean_square.data());
    steps += r.steps;
    passes += r.delay_iterations;
  }
  state.counters["state_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * g.n(), benchmark::Counter::kIsRate);
  state.counters["passes_per_step"] = static_cast<double>(passes) / static_cast<double>(std::max(1L, steps));
}
BENCHMARK(BM_SimulatorThroughput)->Arg(0)->Arg(500)->Arg(20000)->Arg(23456)->Unit(benchmark::kMillisecond);

// The dynamic-size path (n = 9: the quarter car padded with 5 decoupled states).
void BM_SimulatorThroughputDynamic(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::DelayedPlant g4 = sim::QuarterCarPlant(qp);
  sim::DelayedPlant g;
  g.A = Eigen::MatrixXd::Zero(9, 9);
  g.A.topLeftCorner(4, 4) = g4.A;
  g.A.bottomRightCorner(5, 5) = -Eigen::MatrixXd::Identity(5, 5);
  g.B1 = Eigen::MatrixXd::Zero(9, 1);
  g.B1.topRows(4) = g4.B1;
  g.B2 = Eigen::MatrixXd::Zero(9, 1);
  g.B2.topRows(4) = g4.B2;
  sim::PlantOutputs o = sim::QuarterCarOutputs(qp).Select({0, 1, 2});
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, 9);
  C.leftCols(4) = o.C;
  o.C = C;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(1, 9);
  K.leftCols(4) = ControllerI();
  const roads::HarmonicRoad road(roads::HarmonicRoadParams{}, 1);
  const sim::Disturbance w = sim::Disturbance::FromSamples(
      road.SamplePeriod(roads::RoadQuantity::kVelocity, 10000).transpose(), 5e-4, true);
  sim::SimulatorOptions so;
  so.duration_s = 100.0;
  so.store_outputs = false;
  long steps = 0;
  for (auto _ : state) {
    const sim::SimulationResult r = sim::Simulate(g, o, K, 0.02, w, so);
    benchmark::DoNotOptimize(r.metrics.mean_square.data());
    steps += r.steps;
  }
  state.counters["state_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * g.n(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorThroughputDynamic)->Unit(benchmark::kMillisecond);

void BM_PaperTablesMonteCarlo(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  sim::PaperTablesOptions opt;
  opt.method = sim::TableMethod::kMonteCarlo;
  opt.monte_carlo.threads = static_cast<int>(state.range(0));
  int runs = 0;
  for (auto _ : state) {
    const sim::PaperTables t = sim::ComputePaperTables(sim::QuarterCarPlant(qp), sim::QuarterCarOutputs(qp), ControllerI(), opt);
    benchmark::DoNotOptimize(t.cells.data());
    runs = t.runs_total;
  }
  state.counters["runs"] = runs;
}
BENCHMARK(BM_PaperTablesMonteCarlo)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_PaperTablesExact(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::PaperTablesOptions opt;
  for (auto _ : state) {
    const sim::PaperTables t = sim::ComputePaperTables(sim::QuarterCarPlant(qp), sim::QuarterCarOutputs(qp), ControllerI(), opt);
    benchmark::DoNotOptimize(t.cells.data());
  }
}
BENCHMARK(BM_PaperTablesExact)->Unit(benchmark::kMillisecond);

// Arg: 0 = FFT, 1 = phasor, 2 = direct; one 5 s period at 0.5 ms (10000 samples).
void BM_RoadSampler(benchmark::State& state) {
  const roads::HarmonicRoad road(roads::HarmonicRoadParams{}, 1);
  const roads::SamplerMethod m = state.range(0) == 0   ? roads::SamplerMethod::kFft
                                 : state.range(0) == 1 ? roads::SamplerMethod::kPhasor
                                                       : roads::SamplerMethod::kDirect;
  Eigen::VectorXd out(10000);
  for (auto _ : state) {
    road.Sample(roads::RoadQuantity::kVelocity, 0.0, 5e-4, Eigen::Ref<Eigen::VectorXd>(out), m);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(roads::ToString(m));
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_RoadSampler)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
