// Tests of the delayed-loop simulator: convergence order for fractional delays (with and without
// the breakpoint treatment, τ >= dt and τ < dt), time vs frequency domain, the fixed-size and
// dynamic code paths against each other, streaming metrics, divergence as a status.

#include "paper_gains.h"
#include "tausynth/sim/simulator.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tausynth/roads/bump_road.h"
#include "tausynth/roads/harmonic_road.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;
using test::ControllerII;

// Scalar test loop ẋ = −x + u(t − τ) + w, u = −5 x: the zero history makes ẋ jump at t = 0, so
// an untreated step across τ or 2τ loses RK4's order.
struct Scalar {
  DelayedPlant g;
  PlantOutputs o;
  Eigen::MatrixXd K;
  Scalar() {
    g.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
    g.B1 = Eigen::MatrixXd::Ones(1, 1);
    g.B2 = Eigen::MatrixXd::Ones(1, 1);
    o.C = Eigen::MatrixXd::Ones(1, 1);
    o.D = Eigen::MatrixXd::Zero(1, 1);
    o.E = Eigen::MatrixXd::Zero(1, 1);
    o.names = {"x"};
    K = Eigen::MatrixXd::Constant(1, 1, -5.0);
  }
};

// x(T) at T = 1 s with dt = 2^-e.
Eigen::VectorXd FinalState(const DelayedPlant& g, const PlantOutputs& o, const Eigen::MatrixXd& K, double tau,
                           const Disturbance& w, int e, int breakpoints) {
  SimulatorOptions so;
  so.duration_s = 1.0;
  so.dt_s = std::ldexp(1.0, -e);
  so.store_outputs = false;
  so.store_states = true;
  so.output_stride = 1 << e;  // columns t = 0 and t = 1
  so.breakpoint_count = breakpoints;
  const SimulationResult r = Simulate(g, o, K, tau, w, so);
  EXPECT_TRUE(r.IsUsable()) << r.BriefReport();
  EXPECT_EQ(r.x.cols(), 2);
  return r.x.col(1);
}

// Observed orders log2(e(dt)/e(dt/2)) for dt = 2^-e0 .. 2^-(e0+3) against a 2^-15 reference.
std::vector<double> ObservedOrders(const DelayedPlant& g, const PlantOutputs& o, const Eigen::MatrixXd& K,
                                   double tau, const Disturbance& w, int breakpoints, std::vector<double>* errs,
                                   int e0 = 6) {
  const Eigen::VectorXd ref = FinalState(g, o, K, tau, w, 15, 3);
  errs->clear();
  for (int e = e0; e <= e0 + 3; ++e) errs->push_back((FinalState(g, o, K, tau, w, e, breakpoints) - ref).norm());
  std::vector<double> orders;
  for (size_t i = 1; i < errs->size(); ++i) orders.push_back(std::log2((*errs)[i - 1] / (*errs)[i]));
  return orders;
}

TEST(Simulator, FourthOrderForFractionalDelay) {
  // τ = 0.2345 s is no multiple of 2^-6 .. 2^-15; the breakpoints τ, 2τ, 3τ fall inside steps.
  Scalar s;
  const Disturbance w = Disturbance::FromScalarFunction([](double t) { return std::cos(t); });
  std::vector<double> errs;
  const std::vector<double> orders = ObservedOrders(s.g, s.o, s.K, 0.2345, w, 3, &errs);
  for (size_t i = 0; i < orders.size(); ++i) {
    SCOPED_TRACE("dt = 2^-" + std::to_string(7 + i));
    EXPECT_GT(orders[i], 3.7);
    EXPECT_LT(orders[i], 4.3);
  }
  EXPECT_LT(errs.back(), 1e-11);

  // The same without stepping onto the breakpoints: far less accurate, order well below 4.
  std::vector<double> errs0;
  const std::vector<double> orders0 = ObservedOrders(s.g, s.o, s.K, 0.2345, w, 0, &errs0);
  EXPECT_GT(errs0.back(), 100 * errs.back());
  EXPECT_LT(orders0.back(), 3.0);
}

TEST(Simulator, FourthOrderForDelayShorterThanStep) {
  // τ = 1.23 ms < dt for every dt tested: the delayed point lies inside the current step.
  Scalar s;
  const Disturbance w = Disturbance::FromScalarFunction([](double t) { return std::cos(t); });
  std::vector<double> errs;
  const std::vector<double> orders = ObservedOrders(s.g, s.o, s.K, 0.00123, w, 3, &errs);
  for (double p : orders) {
    EXPECT_GT(p, 3.6);
    EXPECT_LT(p, 4.6);
  }
  EXPECT_LT(errs.back(), 1e-12);
}

TEST(Simulator, FourthOrderOnQuarterCar) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const Disturbance w =
      Disturbance::FromScalarFunction([](double t) { return 0.3 * std::cos(9 * t) + 0.1 * std::sin(31 * t + 0.4); });
  std::vector<double> errs;
  // dt = 7.8 ms .. 0.98 ms (the tyre mode is at 60 rad/s).
  const std::vector<double> orders = ObservedOrders(g, o, ControllerI(), 0.0123456, w, 3, &errs, 7);
  for (double p : orders) {
    EXPECT_GT(p, 3.8);
    EXPECT_LT(p, 4.2);
  }
}

// Time vs frequency domain: w = cos(ω t) through the delayed closed loop; after the transient,
// the Fourier coefficient of each output over whole periods equals H(jω).
void ExpectSineSteadyStateMatchesFrequencyResponse(double tau) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const Eigen::MatrixXd K = ControllerI();
  const double omega = 2 * M_PI * 2.0;  // 2 Hz, period 0.5 s
  const Disturbance w = Disturbance::FromScalarFunction([omega](double t) { return std::cos(omega * t); });
  SimulatorOptions so;
  so.dt_s = 1e-3;
  so.duration_s = 40.0;
  const SimulationResult r = Simulate(g, o, K, tau, w, so);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  const Eigen::MatrixXcd H = ClosedLoopResponse(g, o, K, tau, omega);
  // Last 20 periods = 10 s = 10000 steps; rectangle rule over whole periods is exact for a sinusoid.
  const long k0 = r.y.cols() - 1 - 10000;
  for (int i = 0; i < o.q(); ++i) {
    std::complex<double> c(0, 0);
    for (long k = k0; k < r.y.cols() - 1; ++k)
      c += r.y(i, k) * std::exp(std::complex<double>(0, -omega * r.t_s(k)));
    c *= 2.0 / 10000.0;
    SCOPED_TRACE(o.names[i]);
    EXPECT_NEAR(std::abs(c), std::abs(H(i, 0)), 1e-6 * std::abs(H(i, 0)));
    EXPECT_NEAR(std::arg(c / H(i, 0)), 0.0, 1e-6);
  }
  if (tau < so.dt_s) {
    // The delayed point inside every step: each whole step's affine fixed point is solved
    // directly, then confirmed by one more pass (2 passes a step, the start-up aside).
    EXPECT_LE(r.delay_iterations, 2 * r.steps + 50);
  }
}

TEST(Simulator, SineSteadyStateMatchesFrequencyResponse) { ExpectSineSteadyStateMatchesFrequencyResponse(0.0173); }

TEST(Simulator, SineSteadyStateMatchesFrequencyResponseForDelayShorterThanStep) {
  ExpectSineSteadyStateMatchesFrequencyResponse(0.0004);
}

TEST(Simulator, SampledAndFunctionDisturbancesAgree) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const roads::HarmonicRoad road(roads::HarmonicRoadParams{}, 11);
  const double dt = 1e-3;
  long M = 0;
  ASSERT_TRUE(road.PeriodInSteps(dt / 2, &M));
  const Disturbance ws = Disturbance::FromSamples(
      road.SamplePeriod(roads::RoadQuantity::kVelocity, M).transpose(), dt / 2, /*periodic=*/true);
  const Disturbance wf = Disturbance::FromScalarFunction([&road](double t) { return road.w_m_per_s(t); });
  SimulatorOptions so;
  so.duration_s = 7.3;  // crosses the 5 s period
  // Whole-step delays need w only on the half-step grid: the two agree to rounding. Fractional
  // delays take a few breakpoint sub-steps, where sampled w is a cubic interpolant.
  for (double tau : {0.0, 0.0005, 0.02, 0.0234}) {
    const bool whole = std::abs(tau / dt - std::round(tau / dt)) < 1e-9;
    const SimulationResult a = Simulate(g, o, ControllerI(), tau, ws, so);
    const SimulationResult b = Simulate(g, o, ControllerI(), tau, wf, so);
    ASSERT_TRUE(a.IsUsable() && b.IsUsable());
    for (int i = 0; i < o.q(); ++i) {
      const double scale = b.y.row(i).cwiseAbs().maxCoeff();
      EXPECT_LT((a.y.row(i) - b.y.row(i)).cwiseAbs().maxCoeff(), (whole ? 1e-10 : 1e-6) * scale)
          << "tau = " << tau << ", " << o.names[i];
    }
  }
}

TEST(Simulator, DynamicAndMultiInputPathsAgreeWithFixedSize) {
  // The quarter car (n = 4, m = 1: fixed-size code) against the same loop written as n = 7 with
  // three decoupled stable states (dynamic code) and with the input split in two (m = 2).
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const Eigen::MatrixXd K = ControllerI();
  const Disturbance w = Disturbance::FromScalarFunction([](double t) { return std::sin(5 * t) + 0.2 * std::cos(40 * t); });
  SimulatorOptions so;
  so.duration_s = 3.0;
  for (const double tau : {0.0217, 0.0004}) {  // the fast loop, and τ < dt (iterated steps)
    SCOPED_TRACE("tau = " + std::to_string(tau));
    const SimulationResult ref = Simulate(g, o, K, tau, w, so);
    ASSERT_TRUE(ref.IsUsable());
    const double scale = ref.y.cwiseAbs().maxCoeff();

    DelayedPlant g7;
    g7.A = Eigen::MatrixXd::Zero(7, 7);
    g7.A.topLeftCorner(4, 4) = g.A;
    g7.A.bottomRightCorner(3, 3) = -Eigen::MatrixXd::Identity(3, 3) * 3.0;
    g7.B1 = Eigen::MatrixXd::Zero(7, 1);
    g7.B1.topRows(4) = g.B1;
    g7.B1(5, 0) = 1.0;
    g7.B2 = Eigen::MatrixXd::Zero(7, 1);
    g7.B2.topRows(4) = g.B2;
    PlantOutputs o7 = o;
    o7.C = Eigen::MatrixXd::Zero(o.q(), 7);
    o7.C.leftCols(4) = o.C;
    Eigen::MatrixXd K7 = Eigen::MatrixXd::Zero(1, 7);
    K7.leftCols(4) = K;
    const SimulationResult r7 = Simulate(g7, o7, K7, tau, w, so);
    ASSERT_TRUE(r7.IsUsable());
    EXPECT_LT((r7.y - ref.y).cwiseAbs().maxCoeff(), 1e-12 * scale);

    DelayedPlant g2 = g;
    g2.B2 = Eigen::MatrixXd(4, 2);
    g2.B2 << g.B2, g.B2;
    PlantOutputs o2 = o;
    o2.D = Eigen::MatrixXd(o.q(), 2);
    o2.D << o.D, o.D;  // u(t − τ) is the sum of the two halves
    Eigen::MatrixXd K2(2, 4);
    K2 << 0.5 * K, 0.5 * K;
    const SimulationResult r2 = Simulate(g2, o2, K2, tau, w, so);
    ASSERT_TRUE(r2.IsUsable());
    EXPECT_LT((r2.y - ref.y).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

TEST(Simulator, TwoDisturbancesSuperpose) {
  // p = 2: the response to (w1, w2) is the sum of the responses to (w1, 0) and (0, w2).
  const QuarterCarParams qp;
  DelayedPlant g = QuarterCarPlant(qp);
  Eigen::MatrixXd B1(4, 2);
  B1 << g.B1, Eigen::Vector4d(0, 0, 1.0 / qp.ms_kg, 0);  // road velocity, and a force on the body
  g.B1 = B1;
  PlantOutputs o = QuarterCarOutputs(qp);
  o.E = Eigen::MatrixXd::Zero(o.q(), 2);
  o.E(0, 1) = 1.0 / qp.ms_kg;  // that force shows directly in the acceleration
  auto f1 = [](double t) { return std::sin(3 * t); };
  auto f2 = [](double t) { return 200.0 * std::cos(11 * t); };
  const Disturbance both = Disturbance::FromFunction(2, [&](double t, double* w) { w[0] = f1(t); w[1] = f2(t); });
  const Disturbance one = Disturbance::FromFunction(2, [&](double t, double* w) { w[0] = f1(t); w[1] = 0; });
  const Disturbance two = Disturbance::FromFunction(2, [&](double t, double* w) { w[0] = 0; w[1] = f2(t); });
  SimulatorOptions so;
  so.duration_s = 2.0;
  const double tau = 0.0311;
  const SimulationResult a = Simulate(g, o, ControllerI(), tau, both, so);
  const SimulationResult b = Simulate(g, o, ControllerI(), tau, one, so);
  const SimulationResult c = Simulate(g, o, ControllerI(), tau, two, so);
  ASSERT_TRUE(a.IsUsable() && b.IsUsable() && c.IsUsable());
  EXPECT_LT((a.y - b.y - c.y).cwiseAbs().maxCoeff(), 1e-12 * a.y.cwiseAbs().maxCoeff());
}

TEST(Simulator, StreamingMetricsEqualStoredMetrics) {
  const QuarterCarParams qp;
  const roads::BumpRoad bump(roads::BumpRoadParams{});
  const Disturbance w = Disturbance::FromScalarFunction([&bump](double t) { return bump.w_m_per_s(t); });
  SimulatorOptions so;
  so.duration_s = 3.0;
  const SimulationResult r = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerI(), 0.024, w, so);
  ASSERT_TRUE(r.IsUsable());
  ASSERT_EQ(r.y.cols(), 3001);
  const OutputMetrics m = ComputeMetrics(r.y, so.dt_s, r.metrics.names);
  EXPECT_LT((m.mean_square - r.metrics.mean_square).cwiseAbs().maxCoeff(), 1e-14 * m.mean_square.maxCoeff());
  EXPECT_EQ(m.peak_abs, r.metrics.peak_abs);
  EXPECT_DOUBLE_EQ(r.metrics.duration_s, 3.0);

  // Stride and state storage.
  so.output_stride = 10;
  so.store_states = true;
  const SimulationResult s = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerI(), 0.024, w, so);
  ASSERT_EQ(s.y.cols(), 301);
  ASSERT_EQ(s.x.cols(), 301);
  EXPECT_DOUBLE_EQ(s.t_s(300), 3.0);
  for (long c = 0; c < 301; ++c) EXPECT_EQ(s.y.col(c), r.y.col(10 * c));
  EXPECT_EQ(s.metrics.mean_square, r.metrics.mean_square);
  EXPECT_DOUBLE_EQ(s.x(1, 150), s.y(2, 150));  // tyre deflection = x2
}

TEST(Simulator, OpenLoopIgnoresDelay) {
  const QuarterCarParams qp;
  const roads::BumpRoad bump(roads::BumpRoadParams{});
  const Disturbance w = Disturbance::FromScalarFunction([&bump](double t) { return bump.w_m_per_s(t); });
  SimulatorOptions so;
  so.duration_s = 2.0;
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(1, 4);
  const SimulationResult a = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), K0, 0.0, w, so);
  const SimulationResult b = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), K0, 0.0377, w, so);
  EXPECT_LT((a.y - b.y).cwiseAbs().maxCoeff(), 1e-15 * a.y.cwiseAbs().maxCoeff());
  EXPECT_EQ(b.y.row(3).cwiseAbs().maxCoeff(), 0.0);  // no actuator force
}

TEST(Simulator, ControllerIIDivergesAt24msAsStatus) {
  // Section 5.1: Controller II (BRL, delay ignored) is stable at τ = 0 and unstable at 24 ms.
  const QuarterCarParams qp;
  const roads::BumpRoad bump(roads::BumpRoadParams{});
  const Disturbance w = Disturbance::FromScalarFunction([&bump](double t) { return bump.w_m_per_s(t); });
  SimulatorOptions so;
  so.duration_s = 20.0;
  so.divergence_bound = 1e3;  // metres or m/s: far beyond any physical response
  const SimulationResult ok = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerII(), 0.0, w, so);
  EXPECT_EQ(ok.termination, SimulationTermination::kCompleted);
  EXPECT_LT(ok.metrics.peak_abs(1), 0.1);  // suspension deflection stays below the 0.1 m bump
  const SimulationResult bad = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerII(), 0.024, w, so);
  EXPECT_EQ(bad.termination, SimulationTermination::kDiverged);
  EXPECT_FALSE(bad.IsUsable());
  EXPECT_LT(bad.t_end_s, so.duration_s);
  EXPECT_FALSE(bad.message.empty());
  EXPECT_EQ(bad.y.cols(), bad.steps + 1);
  // Controller I stays stable at 24 ms.
  const SimulationResult one = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerI(), 0.024, w, so);
  EXPECT_EQ(one.termination, SimulationTermination::kCompleted);
  // Without a bound, growth continues until the state is no longer finite.
  so.divergence_bound = std::numeric_limits<double>::infinity();
  so.duration_s = 2000.0;
  so.store_outputs = false;
  const SimulationResult inf = Simulate(QuarterCarPlant(qp), QuarterCarOutputs(qp), ControllerII(), 0.024, w, so);
  EXPECT_EQ(inf.termination, SimulationTermination::kDiverged);
}

TEST(Simulator, InvalidArgumentsThrow) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const Disturbance w = Disturbance::Zero(1);
  SimulatorOptions so;
  EXPECT_THROW(Simulate(g, o, Eigen::MatrixXd::Zero(1, 3), 0.0, w, so), std::invalid_argument);
  EXPECT_THROW(Simulate(g, o, ControllerI(), -0.01, w, so), std::invalid_argument);
  EXPECT_THROW(Simulate(g, o, ControllerI(), 0.0, Disturbance::Zero(2), so), std::invalid_argument);
  so.dt_s = 0.0;
  std::string why;
  EXPECT_FALSE(so.IsValid(&why));
  EXPECT_NE(why.find("dt_s"), std::string::npos);
  EXPECT_THROW(Simulate(g, o, ControllerI(), 0.0, w, so), std::invalid_argument);
  so = SimulatorOptions{};
  // Samples not at dt/2, and samples too short.
  EXPECT_THROW(Simulate(g, o, ControllerI(), 0.0, Disturbance::FromSamples(Eigen::MatrixXd::Zero(1, 100000), 3e-4, true), so),
               std::invalid_argument);
  so.duration_s = 1.0;
  EXPECT_THROW(Simulate(g, o, ControllerI(), 0.0, Disturbance::FromSamples(Eigen::MatrixXd::Zero(1, 1000), 5e-4, false), so),
               std::invalid_argument);
  EXPECT_NO_THROW(Simulate(g, o, ControllerI(), 0.0, Disturbance::FromSamples(Eigen::MatrixXd::Zero(1, 2001), 5e-4, false), so));
  EXPECT_EQ(SimulationTerminationFromString(ToString(SimulationTermination::kDiverged)), SimulationTermination::kDiverged);
  EXPECT_THROW(SimulationTerminationFromString("nope"), std::invalid_argument);
}

TEST(Disturbance, SampleInterpolationIsCubic) {
  // Between grid points the 4-point Lagrange interpolant reproduces cubics exactly.
  const double h = 0.01;
  Eigen::MatrixXd s(1, 50);
  auto f = [](double t) { return 1 + 2 * t - 3 * t * t + 0.5 * t * t * t; };
  for (int j = 0; j < 50; ++j) s(0, j) = f(j * h);
  const Disturbance d = Disturbance::FromSamples(s, h, false);
  for (double t : {0.0, 0.0037, 0.2455, 0.4801, 0.49}) {
    double w;
    d.Eval(t, &w);
    EXPECT_NEAR(w, f(t), 1e-13) << t;
  }

}

// SimulatorOptions::wall_limit_s: a run past its wall-clock limit stops with kTimeLimit at the
// next check (every 4096 steps), with the outputs up to there equal to the unlimited run's; on
// the delayed fast path and on the delay-free path.
TEST(Simulator, WallLimitStopsTheRunWithTimeLimitAndKeepsItsPrefix) {
  const QuarterCarParams qp;
  const DelayedPlant g = QuarterCarPlant(qp);
  const PlantOutputs o = QuarterCarOutputs(qp);
  const Disturbance w = Disturbance::FromScalarFunction([](double t) { return std::sin(5 * t); });
  for (double tau : {0.0, 0.02}) {
    SCOPED_TRACE(tau);
    SimulatorOptions so;
    so.dt_s = 1e-4;
    so.duration_s = 10.0;  // 100000 steps
    const SimulationResult full = Simulate(g, o, ControllerI(), tau, w, so);
    ASSERT_EQ(full.termination, SimulationTermination::kCompleted) << full.BriefReport();
    so.wall_limit_s = 0.0;
    const SimulationResult cut = Simulate(g, o, ControllerI(), tau, w, so);
    EXPECT_EQ(cut.termination, SimulationTermination::kTimeLimit) << cut.BriefReport();
    EXPECT_EQ(ToString(cut.termination), "time_limit");
    EXPECT_NE(cut.message.find("wall-clock limit"), std::string::npos) << cut.message;
    EXPECT_LE(cut.steps, 4096);  // the delay-free path checks at step 0, the delayed one at 4096
    EXPECT_LT(cut.t_end_s, 0.5);
    ASSERT_EQ(cut.y.cols(), cut.steps + 1);  // every step stored, and t = 0
    ASSERT_LE(cut.y.cols(), full.y.cols());
    EXPECT_EQ(cut.y, full.y.leftCols(cut.y.cols()));
    so.wall_limit_s = -1.0;
    EXPECT_THROW(Simulate(g, o, ControllerI(), tau, w, so), std::invalid_argument);
  }
}


}  // namespace
}  // namespace tausynth::sim
