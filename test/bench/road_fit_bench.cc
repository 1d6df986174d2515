// Fitting a 10 km road profile at 0.05 m (2·10⁵ samples): despiking, Welch PSD and the Ceres fit
// of Eq. (31). Target: ≤ 0.5 s. Run with --benchmark_repetitions=9 for the median.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "tausynth/roads/psd_fit.h"
#include "tausynth/roads/road_profile.h"
#include "tausynth/roads/welch_psd.h"

namespace {

using namespace tausynth::roads;

const RoadProfile& TenKilometres() {
  static const RoadProfile p = [] {
    ProfileGenerationOptions g;
    g.length_m = 10000.0;
    g.dx_m = 0.05;
    g.seed = 1;
    g.random_amplitudes = true;
    return GenerateRoadProfile(TwoSlopePsd{}, g);  // the paper's road, Sg0 = 256e−6 m³
  }();
  return p;
}

// The whole fit, PSD included, with the default options (what `tausynth road fit` runs).
void BM_FitRoadPsd10km(benchmark::State& state) {
  const RoadProfile& p = TenKilometres();
  PsdFitSummary s;
  for (auto _ : state) {
    s = FitRoadPsd(p);
    benchmark::DoNotOptimize(s.psd.Sg0_m3);
  }
  state.counters["samples"] = static_cast<double>(p.size());
  state.counters["bins"] = s.num_bins;
  state.counters["welch_s"] = s.welch_time_s;
  state.counters["fit_s"] = s.fit_time_s;
  if (!s.IsUsable()) state.SkipWithError("fit not usable");
}
BENCHMARK(BM_FitRoadPsd10km)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

// Parts: the Welch estimate alone and the generation of the profile.
void BM_WelchPsd10km(benchmark::State& state) {
  const RoadProfile& p = TenKilometres();
  for (auto _ : state) benchmark::DoNotOptimize(EstimateWelchPsd(p).S_m3.data());
}
BENCHMARK(BM_WelchPsd10km)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_GenerateRoadProfile10km(benchmark::State& state) {
  ProfileGenerationOptions g;
  g.length_m = 10000.0;
  g.dx_m = 0.05;
  for (auto _ : state) benchmark::DoNotOptimize(GenerateRoadProfile(TwoSlopePsd{}, g).z_m.data());
}
BENCHMARK(BM_GenerateRoadProfile10km)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
