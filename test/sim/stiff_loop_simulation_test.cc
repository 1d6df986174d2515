// Stiff loops in the time domain (simulator.h, "Stiff loops"): without delay a loop far faster
// than the step is stepped exactly and agrees with the exact (Lyapunov) output energy; with a
// delay a stable loop the step cannot resolve is "unresolved", never "diverged"; a genuinely
// unstable loop is still "diverged", stiff or not.

#include "tausynth/sim/simulator.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tausynth/sim/delay_margin.h"

namespace tausynth::sim {
namespace {

struct Loop {
  DelayedPlant g;
  PlantOutputs y;
  Eigen::MatrixXd K;
};

// A seeded random stable loop, n = 5, m = 2, p = 1, q = 2, whose closed-loop matrix A + B2 K has
// the eigenvalues −0.5, −3, −40 ± 25j (scaled) and −fast: V diag V⁻¹ with a random V of moderate
// condition, A = (A + B2 K) − B2 K for a random K.
Loop StiffLoop(unsigned seed, double fast) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  const int n = 5;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  D(0, 0) = -0.5;
  D(1, 1) = -3.0;
  D(2, 2) = -40.0;
  D(2, 3) = 25.0;
  D(3, 2) = -25.0;
  D(3, 3) = -40.0;
  D(4, 4) = -fast;
  Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n * n; ++i) V(i) += 0.3 * N(rng);
  Loop l;
  const Eigen::MatrixXd Acl = V * D * V.inverse();
  l.g.B2.resize(n, 2);
  l.K.resize(2, n);
  l.g.B1.resize(n, 1);
  for (int i = 0; i < 2 * n; ++i) l.g.B2(i) = N(rng), l.K(i) = N(rng);
  for (int i = 0; i < n; ++i) l.g.B1(i) = N(rng);
  l.g.A = Acl - l.g.B2 * l.K;
  l.y.C.resize(2, n);
  for (int i = 0; i < 2 * n; ++i) l.y.C(i) = N(rng);
  l.y.D = Eigen::MatrixXd::Zero(2, 2);
  l.y.E = Eigen::MatrixXd::Zero(2, 1);
  l.y.names = {"y1", "y2"};
  return l;
}

// ∫_0^∞ ‖y‖² dt for w(t) = e^{−a t} and zero initial state: the augmented loop ż = F z,
// F = [A + B2 K, B1; 0, −a], z(0) = (0, 1), y = [C, 0] z, energy z(0)ᵀ P z(0) with
// Fᵀ P + P F + CᵀC = 0 (solved by Kronecker products).
double ExactEnergy(const Loop& l, double a) {
  const int n = l.g.n(), N = n + 1;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(N, N);
  F.topLeftCorner(n, n) = l.g.A + l.g.B2 * l.K;
  F.topRightCorner(n, 1) = l.g.B1;
  F(n, n) = -a;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(l.y.q(), N);
  C.leftCols(n) = l.y.C;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  Eigen::MatrixXd L(N * N, N * N);
  const Eigen::MatrixXd Ft = F.transpose();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      L.block(i * N, j * N, N, N) = Ft(i, j) * I;  // Fᵀ ⊗ I: vec(P F)
      if (i == j) L.block(i * N, j * N, N, N) += Ft;  // I ⊗ Fᵀ: vec(Fᵀ P)
    }
  const Eigen::MatrixXd Q = C.transpose() * C;
  const Eigen::VectorXd p = L.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(Q.data(), N * N));
  const Eigen::Map<const Eigen::MatrixXd> P(p.data(), N, N);
  return P(n, n);
}

TEST(StiffLoopSimulation, DelayFreeStiffLoopsMatchTheExactEnergy) {
  const double a = 1.0, T = 30.0;  // the slowest mode, −0.5, has decayed to e^{−15}
  for (double fast : {2e3, 1e5, 1.6e7}) {
    for (unsigned seed : {11u, 12u, 13u}) {
      const Loop l = StiffLoop(seed, fast);
      SimulatorOptions so;
      so.dt_s = 1e-3;
      so.duration_s = T;
      so.store_outputs = false;
      const Disturbance w = Disturbance::FromScalarFunction([a](double t) { return std::exp(-a * t); });
      const SimulationResult r = Simulate(l.g, l.y, l.K, 0.0, w, so);
      ASSERT_EQ(r.termination, SimulationTermination::kCompleted) << r.BriefReport();
      EXPECT_EQ(r.integrator, SimulationIntegrator::kExponential) << fast;
      EXPECT_GE(r.fastest_rate_per_s, 0.99 * fast);
      EXPECT_NEAR(r.rk4_step_limit_s, kRk4ResolvedLimit / r.fastest_rate_per_s, 1e-15);
      const double energy = (r.metrics.mean_square * r.metrics.duration_s).sum();
      const double exact = ExactEnergy(l, a);
      std::printf("fast %.3g seed %u: energy %.12g, exact %.12g, relative error %.2e\n", fast, seed, energy, exact,
                  std::abs(energy - exact) / exact);
      // Measured within 5e-9 (the trapezoidal rule on the 1 ms grid, w quadratic per step); 1e-6 asked.
      EXPECT_NEAR(energy, exact, 1e-6 * exact) << "fast " << fast << " seed " << seed;
    }
  }
}

TEST(StiffLoopSimulation, SlowLoopsKeepRk4) {
  const Loop l = StiffLoop(11u, 200.0);  // dt ρ = 0.2 at 1 ms
  SimulatorOptions so;
  so.duration_s = 1.0;
  const SimulationResult r = Simulate(l.g, l.y, l.K, 0.0, Disturbance::FromScalarFunction([](double) { return 1.0; }), so);
  ASSERT_TRUE(r.IsUsable());
  EXPECT_EQ(r.integrator, SimulationIntegrator::kRk4);
  EXPECT_LE(r.fastest_rate_per_s * so.dt_s, kRk4ResolvedLimit);
}

// ẋ = a x + b k x(t − τ) + w: scalar loops with an exact delay margin.
Loop Scalar(double a, double k) {
  Loop l;
  l.g.A = Eigen::MatrixXd::Constant(1, 1, a);
  l.g.B1 = Eigen::MatrixXd::Ones(1, 1);
  l.g.B2 = Eigen::MatrixXd::Ones(1, 1);
  l.K = Eigen::MatrixXd::Constant(1, 1, k);
  l.y.C = Eigen::MatrixXd::Ones(1, 1);
  l.y.D = Eigen::MatrixXd::Zero(1, 1);
  l.y.E = Eigen::MatrixXd::Zero(1, 1);
  l.y.names = {"x"};
  return l;
}

TEST(StiffLoopSimulation, StableDelayedLoopBeyondTheStepIsUnresolvedNotDiverged) {
  // ẋ = −1e5 x − 1e3 x(t − τ): |k| < |a|, stable for every delay; at dt = 1 ms, dt ρ = 1e5.
  const Loop l = Scalar(-1e5, -1e3);
  const DelayMarginResult dm = ComputeDelayMargin(l.g, l.K);
  ASSERT_TRUE(dm.stable_at_zero);
  ASSERT_TRUE(std::isinf(dm.delay_margin_s));
  SimulatorOptions so;
  so.duration_s = 1.0;
  const SimulationResult r =
      Simulate(l.g, l.y, l.K, 0.002, Disturbance::FromScalarFunction([](double) { return 1.0; }), so);
  EXPECT_EQ(r.termination, SimulationTermination::kUnresolved) << r.BriefReport();
  EXPECT_EQ(ToString(r.termination), "unresolved");
  EXPECT_NE(r.message.find("does not resolve"), std::string::npos) << r.message;
  EXPECT_FALSE(r.IsUsable());
  // At a step that resolves it, the same loop completes and settles at x = 1 / (1e5 + 1e3).
  so.dt_s = 5e-6;
  so.duration_s = 0.01;
  so.store_states = true;
  const SimulationResult fine =
      Simulate(l.g, l.y, l.K, 0.002, Disturbance::FromScalarFunction([](double) { return 1.0; }), so);
  ASSERT_EQ(fine.termination, SimulationTermination::kCompleted) << fine.BriefReport();
  EXPECT_NEAR(fine.x(0, fine.x.cols() - 1), 1.0 / 1.01e5, 1e-9 / 1.01e5);
}

TEST(StiffLoopSimulation, UnstableLoopsAreStillDiverged) {
  SimulatorOptions so;
  so.duration_s = 2.0;
  so.divergence_bound = 1e6;
  const Disturbance one = Disturbance::FromScalarFunction([](double) { return 1.0; });
  {
    // Stiff and delayed: ẋ = −1e4 x(t − τ), delay margin π/2 / 1e4 = 0.157 ms < τ = 1 ms.
    const Loop l = Scalar(0.0, -1e4);
    const SimulationResult r = Simulate(l.g, l.y, l.K, 0.001, one, so);
    EXPECT_EQ(r.termination, SimulationTermination::kDiverged) << r.BriefReport();
  }
  {
    // Resolved and delay-free: ẋ = 20 x − 10 x (open-loop unstable, gain too small).
    so.duration_s = 5.0;
    const Loop l = Scalar(20.0, -10.0);
    const SimulationResult r = Simulate(l.g, l.y, l.K, 0.0, one, so);
    EXPECT_EQ(r.termination, SimulationTermination::kDiverged) << r.BriefReport();
    EXPECT_EQ(r.integrator, SimulationIntegrator::kRk4);
  }
  {
    // Stiff, delay-free and unstable: the exact step diverges as the loop does.
    const Loop l = Scalar(3e4, -1e4);
    const SimulationResult r = Simulate(l.g, l.y, l.K, 0.0, one, so);
    EXPECT_EQ(r.termination, SimulationTermination::kDiverged) << r.BriefReport();
    EXPECT_EQ(r.integrator, SimulationIntegrator::kExponential);
  }
}

}  // namespace
}  // namespace tausynth::sim
