// Outer searches on the paper's quarter car: the largest certified tau_bar at gamma = 11 (to
// 0.1 ms), NLopt against the bisection baseline, and a 20-point frontier. Counters report the
// number of probes (each a certified solve) and the bracket.
#include <benchmark/benchmark.h>

#include "tausynth/contract/config.h"
#include "tausynth/contract/search_json.h"

namespace {

using tausynth::contract::Config;
using tausynth::contract::SearchRequest;

const Config& PaperConfig() {
  static const Config c = tausynth::contract::LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/quarter_car.toml");
  return c;
}

void MaxTauBar(benchmark::State& state, tausynth::synth::BracketAlgorithm alg, bool fixed_gain) {
  SearchRequest req;
  req.validate = false;
  req.gamma = 11.0;
  req.tol_s = 1e-4;
  req.algorithm = alg;
  if (fixed_gain) req.K = *PaperConfig().gain;
  nlohmann::json j;
  for (auto _ : state) j = tausynth::contract::SearchMaxTauBar(PaperConfig(), req);
  state.counters["probes"] = j["probe_count"].get<int>();
  state.counters["nlp_solves"] = j["solves"].get<int>();
  state.counters["newton_steps"] = j["newton_steps"].get<double>();
  state.counters["best_certified_ms"] = j["best_certified"].is_null() ? -1 : 1e3 * j["best_certified"].get<double>();
  state.counters["not_found_beyond_ms"] = j["not_found_beyond"].is_null() ? -1 : 1e3 * j["not_found_beyond"].get<double>();
}

void BM_MaxTauBarNlopt(benchmark::State& s) { MaxTauBar(s, tausynth::synth::BracketAlgorithm::kNlopt, false); }
void BM_MaxTauBarBisection(benchmark::State& s) { MaxTauBar(s, tausynth::synth::BracketAlgorithm::kBisection, false); }
void BM_FixedGainMaxTauBarNlopt(benchmark::State& s) { MaxTauBar(s, tausynth::synth::BracketAlgorithm::kNlopt, true); }
void BM_FixedGainMaxTauBarBisection(benchmark::State& s) { MaxTauBar(s, tausynth::synth::BracketAlgorithm::kBisection, true); }

void BM_Frontier20(benchmark::State& state) {
  SearchRequest req;
  req.validate = false;
  req.points = 20;
  req.tau_bar_max_s = 0.044;
  nlohmann::json j;
  for (auto _ : state) j = tausynth::contract::Frontier(PaperConfig(), req);
  state.counters["certified_points"] = j["certified_points"].get<int>();
  state.counters["nlp_solves"] = j["solves"].get<int>();
}

BENCHMARK(BM_MaxTauBarNlopt)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_MaxTauBarBisection)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_FixedGainMaxTauBarNlopt)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_FixedGainMaxTauBarBisection)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Frontier20)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
