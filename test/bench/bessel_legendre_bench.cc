// Speed of the Bessel–Legendre hierarchy on the quarter car (Eqs. 3, 5; α = 21, β = 42): one
// order-3 single-piece certificate of the 4-state loop (Controller I, γ = 11), and the
// bessel_legendre design's largest certified τ̄ at γ = 11 (true-norm gain search, then the
// greedy cover of pieces). Run with --benchmark_repetitions=5 for medians.
#include <benchmark/benchmark.h>

#include "../synth/quarter_car_plant.h"
#include "methods/bessel_legendre/bessel_legendre_analysis.h"
#include "tausynth/synth/search.h"

namespace {
using namespace tausynth::synth;

void Certificate(benchmark::State& state, double tau_bar) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.order = 3;
  o.pieces = 1;
  DesignResult r;
  for (auto _ : state) r = Certify(p, "bessel_legendre", testing::ControllerI(), 11.0, tau_bar, o);
  state.counters["certified"] = r.certified;
  state.counters["newton_steps"] = r.summary.newton_steps;
}

void BM_BesselLegendreOrder3OnePiece26ms(benchmark::State& state) { Certificate(state, 0.026); }
BENCHMARK(BM_BesselLegendreOrder3OnePiece26ms)->Unit(benchmark::kMillisecond);

void BM_BesselLegendreOrder3OnePiece80ms(benchmark::State& state) { Certificate(state, 0.080); }
BENCHMARK(BM_BesselLegendreOrder3OnePiece80ms)->Unit(benchmark::kMillisecond);

void BM_DesignedMaxTauBarGamma11(benchmark::State& state) {
  const Plant p = testing::QuarterCarPlant();
  SearchOptions so;
  so.method = "bessel_legendre";
  Eigen::MatrixXd k2(1, 4);
  k2 << -89220, -1447, -36650, 1491;
  so.design.seed_gains = {testing::ControllerI(), k2};
  SearchSummary s;
  for (auto _ : state) s = SearchMaxTauBar(p, 11.0, so);
  state.counters["certified_tau_bar_ms"] = 1e3 * s.best_certified;
  state.counters["pieces"] = s.design ? s.design->pieces() : 0;
  state.counters["probes"] = s.probe_count();
}
BENCHMARK(BM_DesignedMaxTauBarGamma11)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
