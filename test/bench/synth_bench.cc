// Speed of one Theorem 1 solve and one BRL solve for the quarter car (Eqs. 3, 5; α = 21, β = 42).
// Run with --benchmark_repetitions=5 for medians; counters report Ipopt iterations and the
// barrier method's Newton steps (the convex solves: BRL, fixed gain, Theorem 1's alternation);
// the *Ipopt benchmarks time the slack-factor NLP of DESIGN.md on the same problems.
#include <benchmark/benchmark.h>

#include <chrono>

#include "../synth/gaussian_plant.h"
#include "../synth/quarter_car_plant.h"
#include "tausynth/synth/design.h"

namespace {
using namespace tausynth::synth;

// Times Design(method, γ = 11, τ̄) and reports the last run's solver effort and certificate.
void TimeDesign(benchmark::State& state, const std::string& method, double tau_bar, const DesignOptions& o) {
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

void BM_BrlQuarterCar(benchmark::State& state) { TimeDesign(state, "brl", 0.0, BrlOptions()); }
BENCHMARK(BM_BrlQuarterCar)->Unit(benchmark::kMillisecond);

void BM_Theorem1QuarterCar(benchmark::State& state) {
  TimeDesign(state, "theorem1", 0.026, Theorem1Options());
}
BENCHMARK(BM_Theorem1QuarterCar)->Unit(benchmark::kMillisecond)->Iterations(3);

// The BRL with the default starts: from the identity Ipopt stops at a stationary point with L
// singular (t = 0, not certified); the first seeded random start reaches the barrier's margin.
void BM_BrlQuarterCarIpopt(benchmark::State& state) {
  TimeDesign(state, "brl", 0.0, IpoptPath(DesignOptions()));
}
BENCHMARK(BM_BrlQuarterCarIpopt)->Unit(benchmark::kMillisecond);

void BM_Theorem1QuarterCarIpopt(benchmark::State& state) {
  TimeDesign(state, "theorem1", 0.026, IpoptPath(Theorem1Options()));
}
BENCHMARK(BM_Theorem1QuarterCarIpopt)->Unit(benchmark::kMillisecond)->Iterations(3);

// The fixed-gain analysis (convex; barrier method) of the paper's gain at γ = 11, τ̄ = 26 ms.
void BM_FixedGainQuarterCar(benchmark::State& state) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  int newton = 0;
  bool certified = false;
  for (auto _ : state) {
    const DesignResult r = Certify(p, "fixed_gain", testing::ControllerI(), 11.0, 0.026, o);
    newton = r.summary.newton_steps;
    certified = r.certified;
  }
  state.counters["newton_steps"] = newton;
  state.counters["certified"] = certified;
}
BENCHMARK(BM_FixedGainQuarterCar)->Unit(benchmark::kMillisecond);

// How one Theorem 1 design grows with the state dimension: a seeded random plant with n states,
// 2 inputs (A/4 Gaussian, D12 = [0; I]), gamma = 50, tau_bar = 10 ms, the barrier alternation
// from one start. Counters: Newton steps, the time of one step, and the LMI variables of the
// problem (P, X, Z, Q symmetric, Y full, K): the Newton system is dense in them, so a step costs
// O(vars^2 * sum of block sizes^2) to assemble and O(vars^3) to factor.
Plant RandomPlant(int n) { return testing::GaussianPlant(n, 2, 1000 + n); }

void BM_Theorem1StateDimension(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Plant p = RandomPlant(n);
  DesignOptions o;
  o.random_starts = 0;  // the BRL seed (the default) and its gain are the starts
  DesignSummary s;
  bool certified = false;
  double wall = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const DesignResult r = Design(p, "theorem1", 50.0, 0.01, o);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s = r.summary;
    certified = r.certified;
  }
  const int vars = 4 * n * (n + 1) / 2 + n * n + 2 * n;
  state.counters["n"] = n;
  state.counters["variables"] = vars;
  state.counters["newton_steps"] = s.newton_steps;
  state.counters["ms_per_newton_step"] = s.newton_steps > 0 ? 1e3 * wall / s.newton_steps : 0.0;
  state.counters["certified"] = certified;
}
BENCHMARK(BM_Theorem1StateDimension)->Arg(4)->Arg(8)->Arg(12)->Arg(16)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
