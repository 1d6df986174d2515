// Speed of one Theorem 1 solve and one BRL solve for the quarter car (Eqs. 3, 5; α = 21, β = 42).
// Run with --benchmark_repetitions=5 for medians; counters report Ipopt iterations and the
// barrier method's Newton steps (the convex solves: BRL, fixed gain, Theorem 1's alternation);
// the *Ipopt benchmarks time the slack-factor NLP of DESIGN.md on the same problems.
#include <benchmark/benchmark.h>

#include "../synth/quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace {
using namespace tausynth::synth;

// Times Design(method, γ = 11, τ̄) and reports the last run's solver effort and certificate.
void TimeDesign(benchmark::State& state, Method method, double tau_bar, const DesignOptions& o) {
  const Plant p = testing::QuarterCarPlant();
  DesignSummary s;
  bool certified = false;
  for (auto _ : state) {
    const DesignResult r = Design(p, method, 11.0, tau_bar, o);
    s = r.summary;
    certified = r.certified;
  }
  state.counters["ipopt_iterations"] = s.ipopt_iterations;
  state.counters["newton_steps"] = s.newton_steps;
  state.counters["certified"] = certified;
}

DesignOptions BrlOptions() {
  DesignOptions o;
  o.random_starts = 0;
  return o;
}

// Theorem 1 from the paper's Controller I alone.
DesignOptions Theorem1Options() {
  DesignOptions o;
  o.random_starts = 0;
  o.brl_seed = false;
  o.seed_gains.push_back(testing::ControllerI());
  return o;
}

// The NLP over Cholesky and slack factors in Ipopt (--solver ipopt) instead of the barrier.
DesignOptions IpoptPath(DesignOptions o) {
  o.backend = Backend::kIpopt;
  return o;
}

void BM_BrlQuarterCar(benchmark::State& state) { TimeDesign(state, Method::kBrl, 0.0, BrlOptions()); }
BENCHMARK(BM_BrlQuarterCar)->Unit(benchmark::kMillisecond);

void BM_Theorem1QuarterCar(benchmark::State& state) {
  TimeDesign(state, Method::kTheorem1, 0.026, Theorem1Options());
}
BENCHMARK(BM_Theorem1QuarterCar)->Unit(benchmark::kMillisecond)->Iterations(3);

// The BRL with the default starts: from the identity Ipopt stops at a stationary point with L
// singular (t = 0, not certified); the first seeded random start reaches the barrier's margin.
void BM_BrlQuarterCarIpopt(benchmark::State& state) {
  TimeDesign(state, Method::kBrl, 0.0, IpoptPath(DesignOptions()));
}
BENCHMARK(BM_BrlQuarterCarIpopt)->Unit(benchmark::kMillisecond);

void BM_Theorem1QuarterCarIpopt(benchmark::State& state) {
  TimeDesign(state, Method::kTheorem1, 0.026, IpoptPath(Theorem1Options()));
}
BENCHMARK(BM_Theorem1QuarterCarIpopt)->Unit(benchmark::kMillisecond)->Iterations(3);

// The fixed-gain analysis (convex; barrier method) of the paper's gain at γ = 11, τ̄ = 26 ms.
void BM_FixedGainQuarterCar(benchmark::State& state) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  int newton = 0;
  bool certified = false;
  for (auto _ : state) {
    const DesignResult r = AnalyzeFixedGain(p, testing::ControllerI(), 11.0, 0.026, o);
    newton = r.summary.newton_steps;
    certified = r.certified;
  }
  state.counters["newton_steps"] = newton;
  state.counters["certified"] = certified;
}
BENCHMARK(BM_FixedGainQuarterCar)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
