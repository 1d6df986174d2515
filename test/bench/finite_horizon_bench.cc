// Speed of the exact finite-horizon expectation (finite_horizon_rms.h).
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
//   BM_FiniteHorizonAll24Cells: all 24 (S_g, τ, open/closed) cells of Tables 1–3 at T = 5 s, one
//     FiniteHorizonRms call per cell (400 runs of 5 s each), on the given number of threads.
//   BM_PaperTablesExactFinite: the same table through ComputePaperTables(kExactFiniteHorizon),
//     which simulates the open loop once and the closed loop once per τ and rescales to each S_g.
//   BM_FiniteHorizonOneCell: one closed-loop cell (τ = 20 ms), T = 5 s and 100 s.

#include <benchmark/benchmark.h>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/finite_horizon_rms.h"
#include "tausynth/sim/paper_tables.h"
#include "tausynth/sim/quarter_car.h"

namespace {

using namespace tausynth;

Eigen::MatrixXd ControllerI() { return sim::PaperControllerI(); }

// Arg: threads.
void BM_FiniteHorizonAll24Cells(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::DelayedPlant g = sim::QuarterCarPlant(qp);
  const sim::PlantOutputs o = sim::QuarterCarOutputs(qp).Select({0, 1, 2});
  const Eigen::MatrixXd K = ControllerI();
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(1, 4);
  sim::FiniteHorizonRmsOptions fo;
  fo.horizon_s = 5.0;
  fo.threads = static_cast<int>(state.range(0));
  long runs = 0;
  for (auto _ : state) {
    for (double Sg0 : {16e-6, 64e-6, 256e-6, 1024e-6}) {
      roads::HarmonicRoadParams road;
      road.psd.Sg0_m3 = Sg0;
      for (double tau : {0.0, 0.020, 0.040}) {
        for (int loop = 0; loop < 2; ++loop) {
          const sim::FiniteHorizonRmsResult r = sim::FiniteHorizonRms(g, o, loop ? K : K0, loop ? tau : 0.0, road, fo);
          benchmark::DoNotOptimize(r.mean_square.data());
          runs += r.simulations;
        }
      }
    }
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FiniteHorizonAll24Cells)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PaperTablesExactFinite(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::DelayedPlant g = sim::QuarterCarPlant(qp);
  const sim::PlantOutputs o = sim::QuarterCarOutputs(qp);
  sim::PaperTablesOptions opt;
  opt.method = sim::TableMethod::kExactFiniteHorizon;
  opt.horizon_s = 5.0;
  opt.monte_carlo.threads = 2;
  for (auto _ : state) {
    const sim::PaperTables t = sim::ComputePaperTables(g, o, ControllerI(), opt);
    benchmark::DoNotOptimize(t.cells.data());
  }
}
BENCHMARK(BM_PaperTablesExactFinite)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: T in s; two threads.
void BM_FiniteHorizonOneCell(benchmark::State& state) {
  const sim::QuarterCarParams qp;
  const sim::DelayedPlant g = sim::QuarterCarPlant(qp);
  const sim::PlantOutputs o = sim::QuarterCarOutputs(qp).Select({0, 1, 2});
  sim::FiniteHorizonRmsOptions fo;
  fo.horizon_s = static_cast<double>(state.range(0));
  fo.threads = 2;
  for (auto _ : state) {
    const sim::FiniteHorizonRmsResult r =
        sim::FiniteHorizonRms(g, o, ControllerI(), 0.020, roads::HarmonicRoadParams{}, fo);
    benchmark::DoNotOptimize(r.mean_square.data());
  }
}
BENCHMARK(BM_FiniteHorizonOneCell)->Arg(5)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
