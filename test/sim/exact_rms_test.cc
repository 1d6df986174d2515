// Tests of the exact steady-state RMS at the harmonics of Eq. (32): a closed form for a
// first-order loop, agreement with long simulations (time vs frequency domain), independence of
// the phases, scaling, the open-loop variant, channels.

#include "paper_gains.h"
#include "tausynth/sim/exact_rms.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;

TEST(ExactRms, FirstOrderClosedForm) {
  // ẋ = a x + b w, y = x, no control: |H(jω)|² = b² / (ω² + a²).
  DelayedPlant g;
  g.A = Eigen::MatrixXd::Constant(1, 1, -2.0);
  g.B1 = Eigen::MatrixXd::Constant(1, 1, 3.0);
  g.B2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  PlantOutputs o;
  o.C = Eigen::MatrixXd::Ones(1, 1);
  o.D = Eigen::MatrixXd::Zero(1, 1);
  o.E = Eigen::MatrixXd::Zero(1, 1);
  o.names = {"x"};
  Eigen::VectorXd a(3), w(3);
  a << 1.0, 0.5, 0.25;
  w << 1.0, 2.0, 7.0;
  double expect = 0.0;
  for (int i = 0; i < 3; ++i) expect += 0.5 * a(i) * a(i) * 9.0 / (w(i) * w(i) + 4.0);
  const ExactRmsResult r = ExactSteadyStateRms(g, o, Eigen::MatrixXd::Zero(1, 1), 0.3, a, w);
  EXPECT_NEAR(r.mean_square(0), expect, 1e-14);
  EXPECT_NEAR(r.rms(0), std::sqrt(expect), 1e-14);
  EXPECT_TRUE(r.finite);
  // With u = k x(t − τ): |H|² = b² / |jω − a − k e^{−jωτ}|².
  const double k = -1.5, tau = 0.2;
  double expect_cl = 0.0;
  for (int i = 0; i < 3; ++i) {
    const std::complex<double> den(2.0 - k * std::cos(w(i) * tau), w(i) + k * std::sin(w(i) * tau));
    expect_cl += 0.5 * a(i) * a(i) * 9.0 / std::norm(den);
  }
  const ExactRmsResult c = ExactSteadyStateRms(g, o, Eigen::MatrixXd::Constant(1, 1, k), tau, a, w);
  EXPECT_NEAR(c.mean_square(0), expect_cl, 1e-14);
}

// Steady-state mean square by simulation over whole periods [T0, T0 + 5 s·P].
Eigen::VectorXd SimulatedSteadyState(const DelayedPlant& g, const PlantOutputs& o, const Eigen::MatrixXd& K,
                                     double tau, const roads::HarmonicRoad& road, double dt = 1e-3) {
  long M = 0;
  EXPECT_TRUE(road.PeriodInSteps(dt / 2, &M));
  const Disturbance w =
      Disturbance::FromSamples(road.SamplePeriod(roads::RoadQuantity::kVelocity, M).transpose(), dt / 2, true);
  SimulatorOptions so;
  so.dt_s = dt;
  so.store_outputs = false;
  // The passive body mode decays only as about e^{−0.4 t}: wait 80 s for the transient to vanish.
  so.metrics_start_s = 80.0;
  so.duration_s = 80.0 + 2 * road.period_s();
  const SimulationResult r = Simulate(g, o, K, tau, w, so);
  EXPECT_TRUE(r.IsUsable());
  return r.metrics.mean_square;
}

TEST(ExactRms, AgreesWithSimulatedSteadyState) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const roads::HarmonicRoadParams rp;
  const roads::HarmonicRoad road(rp, 2024);
  for (double tau : {0.0, 0.02, 0.0333}) {
    const ExactRmsResult e = ExactSteadyStateRms(g, o, ControllerI(), tau, rp);
    const Eigen::VectorXd s = SimulatedSteadyState(g, o, ControllerI(), tau, road);
    for (int i = 0; i < o.q(); ++i)
      EXPECT_NEAR(s(i), e.mean_square(i), 1e-6 * e.mean_square(i)) << o.names[i] << ", tau = " << tau;
  }
  const ExactRmsResult e0 = ExactSteadyStateRmsOpenLoop(g, o, rp);
  const Eigen::VectorXd s0 = SimulatedSteadyState(g, o, Eigen::MatrixXd::Zero(1, 4), 0.0, road);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s0(i), e0.mean_square(i), 1e-6 * e0.mean_square(i)) << o.names[i];
  EXPECT_EQ(e0.mean_square(3), 0.0);  // no force in open loop
}

TEST(ExactRms, IndependentOfPhases) {
  // ../shared/paper/NOTES.md item 6: every draw has the same steady-state mean square over whole periods.
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp).Select({0, 1, 2});
  const roads::HarmonicRoadParams rp;
  const Eigen::VectorXd a = SimulatedSteadyState(g, o, ControllerI(), 0.02, roads::HarmonicRoad(rp, 1));
  const Eigen::VectorXd b = SimulatedSteadyState(g, o, ControllerI(), 0.02, roads::HarmonicRoad(rp, 99));
  EXPECT_LT(((a - b).array() / a.array()).abs().maxCoeff(), 1e-6);
}

TEST(ExactRms, ScalesWithRoughnessAndOpenLoopIsZeroGain) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  roads::HarmonicRoadParams rp;
  const ExactRmsResult a = ExactSteadyStateRms(g, o, ControllerI(), 0.04, rp);
  rp.psd.Sg0_m3 *= 4.0;
  const ExactRmsResult b = ExactSteadyStateRms(g, o, ControllerI(), 0.04, rp);
  EXPECT_LT((b.rms - 2.0 * a.rms).cwiseAbs().maxCoeff(), 1e-12 * b.rms.maxCoeff());
  const ExactRmsResult ol = ExactSteadyStateRmsOpenLoop(g, o, rp);
  const ExactRmsResult k0 = ExactSteadyStateRms(g, o, Eigen::MatrixXd::Zero(1, 4), 0.04, rp);
  EXPECT_LT((ol.mean_square - k0.mean_square).cwiseAbs().maxCoeff(), 1e-15 * ol.mean_square.maxCoeff());
  EXPECT_EQ(a.Index("tyre_defl"), 2);
  EXPECT_EQ(a.Index("nope"), -1);
}

TEST(ExactRms, PicksTheDisturbanceChannel) {
  // p = 2 with the road in channel 1 gives what p = 1 gives.
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  DelayedPlant g2 = g;
  g2.B1 = Eigen::MatrixXd(4, 2);
  g2.B1 << Eigen::Vector4d(1, 2, 3, 4), g.B1;
  PlantOutputs o2 = o;
  o2.E = Eigen::MatrixXd::Zero(o.q(), 2);
  const roads::HarmonicRoadParams rp;
  const ExactRmsResult a = ExactSteadyStateRms(g, o, ControllerI(), 0.02, rp);
  const ExactRmsResult b = ExactSteadyStateRms(g2, o2, ControllerI(), 0.02, rp, 1);
  EXPECT_LT((a.mean_square - b.mean_square).cwiseAbs().maxCoeff(), 1e-15 * a.mean_square.maxCoeff());
  EXPECT_THROW(ExactSteadyStateRms(g2, o2, ControllerI(), 0.02, rp, 2), std::invalid_argument);
  EXPECT_THROW(ExactSteadyStateRms(g, o, ControllerI(), -1.0, rp), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::sim
