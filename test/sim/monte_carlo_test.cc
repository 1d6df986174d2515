// Tests of the seeded Monte Carlo of Eqs. (33)–(35): thread-count independence, seeds, agreement
// with the exact expectation (a representative subset of the tables; the whole tables are in
// paper_tables_test), spread, progress, divergence as a status.

#include "paper_gains.h"
#include "tausynth/sim/monte_carlo.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;

struct QuarterCar {
  QuarterCarParams qp;
  DelayedPlant g = QuarterCarPlant(qp);
  PlantOutputs o = QuarterCarOutputs(qp).Select({0, 1, 2});
};

TEST(MonteCarlo, ThreadCountDoesNotChangeResults) {
  QuarterCar qc;
  MonteCarloOptions mc;
  mc.runs = 7;
  mc.duration_s = 12.0;
  mc.threads = 1;
  const MonteCarloSummary a = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0234, roads::HarmonicRoadParams{}, mc);
  mc.threads = 2;
  const MonteCarloSummary b = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0234, roads::HarmonicRoadParams{}, mc);
  mc.threads = 5;
  const MonteCarloSummary c = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0234, roads::HarmonicRoadParams{}, mc);
  ASSERT_TRUE(a.IsUsable() && b.IsUsable() && c.IsUsable());
  EXPECT_EQ(a.threads_used, 1);
  EXPECT_EQ(b.threads_used, 2);
  // Bit-identical.
  EXPECT_EQ(a.per_draw_mean_square, b.per_draw_mean_square);
  EXPECT_EQ(a.per_draw_mean_square, c.per_draw_mean_square);
  EXPECT_EQ(a.mean_square, b.mean_square);
  EXPECT_EQ(a.rms_std, c.rms_std);
  EXPECT_EQ(a.seeds, b.seeds);
  // A different base seed gives different draws.
  mc.base_seed += 1;
  const MonteCarloSummary d = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0234, roads::HarmonicRoadParams{}, mc);
  EXPECT_NE(a.per_draw_mean_square, d.per_draw_mean_square);
}

TEST(MonteCarlo, SeedsDependOnBaseAndIndexOnly) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t base : {0ull, 1ull, 2ull})
    for (std::uint64_t i = 0; i < 1000; ++i) seen.insert(DrawSeed(base, i));
  EXPECT_EQ(seen.size(), 3000u);
  EXPECT_EQ(DrawSeed(5, 17), DrawSeed(5, 17));
}

TEST(MonteCarlo, AgreesWithExactExpectationWithinOnePercent) {
  // A representative subset of Tables 1–3: S_g(Ω0) = 256e-6 m³, τ = 0, 20, 40 ms, closed loop,
  // and the open loop; 100 draws of T = 100 s as in the paper. RMS scales exactly with
  // sqrt(S_g(Ω0)), so the other rows behave the same (all 24 cells: paper_tables_test).
  QuarterCar qc;
  const roads::HarmonicRoadParams rp;
  MonteCarloOptions mc;  // 100 runs, 100 s, 1 ms
  int calls = 0, last = 0;
  bool monotone = true;
  mc.progress = [&](int done, int total) {
    ++calls;
    monotone = monotone && done == last + 1 && total == 100;
    last = done;
  };
  for (double tau : {0.0, 0.02, 0.04}) {
    calls = last = 0;
    const MonteCarloSummary s = RunMonteCarlo(qc.g, qc.o, ControllerI(), tau, rp, mc);
    ASSERT_TRUE(s.IsUsable()) << s.BriefReport();
    EXPECT_EQ(calls, 100);
    EXPECT_TRUE(monotone);
    const ExactRmsResult e = ExactSteadyStateRms(qc.g, qc.o, ControllerI(), tau, rp);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.rms(i), e.rms(i), 0.01 * e.rms(i)) << qc.o.names[i] << ", tau = " << tau;
      // Only the start-up transient differs between draws (../shared/paper/NOTES.md item 6): tiny spread.
      EXPECT_LT(s.rms_std(i), 0.01 * s.rms(i));
      EXPECT_LE(s.rms_min(i), s.rms(i));
      EXPECT_GE(s.rms_max(i), s.rms_mean(i));
    }
  }
  const MonteCarloSummary ol = RunMonteCarlo(qc.g, qc.o, Eigen::MatrixXd::Zero(1, 4), 0.0, rp, mc);
  const ExactRmsResult eo = ExactSteadyStateRmsOpenLoop(qc.g, qc.o, rp);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ol.rms(i), eo.rms(i), 0.01 * eo.rms(i)) << qc.o.names[i];
}

TEST(MonteCarlo, NonDividingStepUsesFullLengthSamples) {
  // dt/2 = 0.35 ms does not divide the 5 s period: the road is sampled over [0, T] instead.
  QuarterCar qc;
  const roads::HarmonicRoadParams rp;
  MonteCarloOptions mc;
  mc.runs = 4;
  mc.duration_s = 40.0;
  mc.simulator.dt_s = 7e-4;
  const MonteCarloSummary a = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.02, rp, mc);
  mc.simulator.dt_s = 1e-3;
  const MonteCarloSummary b = RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.02, rp, mc);
  ASSERT_TRUE(a.IsUsable() && b.IsUsable());
  // Same seeds, same roads; the step changes the RMS far below the Monte Carlo tolerance.
  EXPECT_LT(((a.rms - b.rms).array() / b.rms.array()).abs().maxCoeff(), 1e-4);
}

TEST(MonteCarlo, UnstableLoopIsAStatus) {
  // Controller II (Section 5.1) is unstable at τ = 40 ms.
  QuarterCar qc;
  const Eigen::MatrixXd K2 = PaperControllerII();
  MonteCarloOptions mc;
  mc.runs = 3;
  mc.duration_s = 30.0;
  mc.simulator.divergence_bound = 1e3;
  const MonteCarloSummary s = RunMonteCarlo(qc.g, qc.o, K2, 0.04, roads::HarmonicRoadParams{}, mc);
  EXPECT_EQ(s.termination, MonteCarloTermination::kSomeDiverged);
  EXPECT_EQ(s.diverged, 3);
  EXPECT_FALSE(s.IsUsable());
  EXPECT_FALSE(s.message.empty());
  EXPECT_TRUE(std::isnan(s.per_draw_mean_square(0, 0)));
}

TEST(MonteCarlo, InvalidOptionsThrow) {
  QuarterCar qc;
  MonteCarloOptions mc;
  mc.runs = 0;
  std::string why;
  EXPECT_FALSE(mc.IsValid(&why));
  EXPECT_NE(why.find("runs"), std::string::npos);
  EXPECT_THROW(RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0, roads::HarmonicRoadParams{}, mc), std::invalid_argument);
  mc = MonteCarloOptions{};
  mc.disturbance_index = 1;
  EXPECT_THROW(RunMonteCarlo(qc.g, qc.o, ControllerI(), 0.0, roads::HarmonicRoadParams{}, mc), std::invalid_argument);
  EXPECT_EQ(MonteCarloTerminationFromString(ToString(MonteCarloTermination::kSomeDiverged)),
            MonteCarloTermination::kSomeDiverged);
}

}  // namespace
}  // namespace tausynth::sim
