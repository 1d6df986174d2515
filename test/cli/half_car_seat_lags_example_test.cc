// data/examples/half_car_seat_lags.toml, loaded through the config parser, against an
// independent derivation: the plant assembled again from its energies (../common/lagrange_plant.h;
// the file was written from Newton's equations), the textbook mass, damping and stiffness
// matrices in absolute coordinates plus the lags' poles, energy dissipation with the lagged
// actuators, and static equilibria.
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "../common/brl_min_gamma_run.h"
#include "../common/lagrange_plant.h"
#include "../synth/riccati_reference.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/synth/solver_types.h"

namespace tausynth::contract {
namespace {

using test_support::LagrangePlant;
using test_support::RowRelDiff;

// The parameters the file states in its header (SI).
constexpr double kM = 1200.0, kI = 2100.0, kMf = 100.0, kMr = 100.0;
constexpr double kKs = 20000.0, kCs = 1500.0, kKt = 190000.0, kA = 1.2, kB = 1.4;
constexpr double kMp = 80.0, kKp = 8000.0, kCp = 500.0, kXp = 0.3, kT = 0.020;

const Config& File() {
  static const Config c =
      LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car_seat_lags.toml");
  return c;
}

// q = [z_c, th, z_uf, z_ur, z_p]; s = [d_sf, d_sr, d_tf, d_tr, d_p]; the assembly's order is
// [s; q'; f]. The file's x = [d_sf, d_sr, d_tf, d_tr, z_c', th', z_uf', z_ur', d_p, z_p', f_f, f_r]
// is that order permuted: x_i = assembly state kPerm[i].
const std::vector<int> kPerm = {0, 1, 2, 3, 5, 6, 7, 8, 4, 9, 10, 11};

LagrangePlant SeatCar() {
  LagrangePlant p;
  Eigen::VectorXd mass(5);
  mass << kM, kI, kMf, kMr, kMp;
  p.mass = mass.asDiagonal();
  p.J.resize(5, 5);
  p.J << 1, kA, -1, 0, 0,    // d_sf = z_c + a th - z_uf
         1, -kB, 0, -1, 0,   // d_sr = z_c - b th - z_ur
         0, 0, 1, 0, 0,      // d_tf = z_uf - r_f
         0, 0, 0, 1, 0,      // d_tr = z_ur - r_r
         -1, -kXp, 0, 0, 1;  // d_p = z_p - z_c - x_p th
  p.R = Eigen::MatrixXd::Zero(5, 2);
  p.R(2, 0) = -1.0;
  p.R(3, 1) = -1.0;
  p.E = Eigen::MatrixXd::Identity(5, 5);
  p.stiffness.resize(5);
  p.stiffness << kKs, kKs, kKt, kKt, kKp;
  p.damping.resize(5);
  p.damping << kCs, kCs, 0, 0, kCp;
  p.act = {0, 1};
  p.lag_s = kT;
  return p;
}

// Rows of the file's x -> suspension deflection rates (front, rear) and the seat's.
Eigen::MatrixXd Rates() {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(3, 12);
  r(0, 4) = 1, r(0, 5) = kA, r(0, 6) = -1;
  r(1, 4) = 1, r(1, 5) = -kB, r(1, 7) = -1;
  r(2, 9) = 1, r(2, 4) = -1, r(2, 5) = -kXp;
  return r;
}

TEST(HalfCarSeatLagsExample, SizesAndType) {
  const Config& c = File();
  EXPECT_EQ(c.plant.type, "matrices");
  EXPECT_EQ(c.plant.dynamics.n(), 12);
  EXPECT_EQ(c.plant.dynamics.p(), 2);
  EXPECT_EQ(c.plant.dynamics.m(), 2);
  EXPECT_EQ(c.plant.performance.C.rows(), 7);
  EXPECT_EQ(c.plant.performance.D.rows(), 7);
}

TEST(HalfCarSeatLagsExample, EqualsTheLagrangeAssemblyUpToTheStatedPermutation) {
  const LagrangePlant p = SeatCar();
  Eigen::MatrixXd A, B1, B2;
  p.Assemble(&A, &B1, &B2);
  // z = [z_p'', z_c'', th'', 21 d_sf, 21 d_sr, 42 d_tf, 42 d_tr], assembly order.
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(7, 12), D12 = Eigen::MatrixXd::Zero(7, 2);
  C1.row(0) = A.row(9);
  C1.row(1) = A.row(5);
  C1.row(2) = A.row(6);
  for (int i = 0; i < 4; ++i) C1(3 + i, i) = i < 2 ? 21.0 : 42.0;
  using test_support::PermuteCols;
  using test_support::PermuteRows;
  const Config& c = File();
  EXPECT_LT(RowRelDiff(c.plant.dynamics.A, PermuteCols(PermuteRows(A, kPerm), kPerm)), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B1, PermuteRows(B1, kPerm)), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B2, PermuteRows(B2, kPerm)), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.performance.C, PermuteCols(C1, kPerm)), 1e-13);
  EXPECT_EQ(c.plant.performance.D.cwiseAbs().maxCoeff(), 0.0);  // through the lags
  EXPECT_EQ(D12.cwiseAbs().maxCoeff(), 0.0);
}

// The lags: T f' = -f + u, nothing mechanical feeds back into f, the command reaches only f.
TEST(HalfCarSeatLagsExample, ActuatorLagsAreFirstOrderAndOneWay) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  EXPECT_EQ(g.A.block(10, 0, 2, 10).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((g.A.block(10, 10, 2, 2) + Eigen::Matrix2d::Identity() / kT).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.B2.bottomRows(2) - Eigen::Matrix2d::Identity() / kT).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(g.B2.topRows(10).cwiseAbs().maxCoeff(), 0.0);
  // The force f acts as the half car's u: column 11 of A is half_car.toml's B2 column 1 on the
  // half car's rows.
  const Config half = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car.toml");
  EXPECT_LT((g.A.block(0, 10, 8, 2) - half.plant.dynamics.B2).cwiseAbs().maxCoeff(), 1e-15);
}

// Absolute coordinates q = [z_c, th, z_uf, z_ur, z_p], road fixed: the textbook M, C, K (the half
// car plus the seat's spring and damper between z_p and the body point z_c + x_p th); the file's
// poles are theirs and the two lag poles -1/T.
TEST(HalfCarSeatLagsExample, PolesAreTheTextbookOnesAndTheLags) {
  Eigen::VectorXd mass(5);
  mass << kM, kI, kMf, kMr, kMp;
  const Eigen::MatrixXd M = mass.asDiagonal();
  auto matrix = [](double s, double t, double p) {  // suspension s, tyre t, seat p coefficients
    Eigen::MatrixXd K(5, 5);
    K << 2 * s + p, (kA - kB) * s + kXp * p, -s, -s, -p,
         (kA - kB) * s + kXp * p, (kA * kA + kB * kB) * s + kXp * kXp * p, -kA * s, kB * s, -kXp * p,
         -s, -kA * s, s + t, 0, 0,
         -s, kB * s, 0, s + t, 0,
         -p, -kXp * p, 0, 0, p;
    return K;
  };
  const Eigen::VectorXcd mech = test_support::SecondOrderEigenvalues(M, matrix(kCs, 0, kCp), matrix(kKs, kKt, kKp));
  Eigen::VectorXcd expected(12);
  expected << mech, std::complex<double>(-1.0 / kT), std::complex<double>(-1.0 / kT);
  const Eigen::VectorXcd poles = File().plant.dynamics.A.eigenvalues();
  EXPECT_LT(test_support::EigenvalueSetDistance(poles, expected), 1e-9);
  EXPECT_LT(poles.real().maxCoeff(), -0.5);
  // The seat alone on a rigid floor: sqrt(k_p/m_p) = 10 rad/s, a seat mode near it.
  int near_seat = 0;
  for (int i = 0; i < poles.size(); ++i) near_seat += std::abs(std::abs(poles[i]) - 10.0) < 1.0;
  EXPECT_EQ(near_seat, 2);
}

// Energy ½ xᵀ P x, P = diag(ks, ks, kt, kt, M, I, m_f, m_r, k_p, m_p, mu, mu) (mu |f|²/2 for the
// lag states): P A + Aᵀ P = [[-2 Σ c r_kᵀ r_k, rᵀ], [r, -2 mu/T I]], r the suspension rates the
// forces work on. It is negative semidefinite iff mu >= T/(4 cs): then the lagged actuator
// stores at least the energy its force can put in.
TEST(HalfCarSeatLagsExample, EnergyWithTheLaggedActuatorsIsDissipated) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::MatrixXd r = Rates();
  for (const double mu : {1.0, kT / (4 * kCs)}) {
    Eigen::VectorXd diag(12);
    diag << kKs, kKs, kKt, kKt, kM, kI, kMf, kMr, kKp, kMp, mu, mu;
    const Eigen::MatrixXd P = diag.asDiagonal();
    Eigen::MatrixXd expected = -2.0 * (kCs * r.row(0).transpose() * r.row(0) + kCs * r.row(1).transpose() * r.row(1) +
                                       kCp * r.row(2).transpose() * r.row(2));
    expected.block(0, 10, 12, 2) += r.topRows(2).transpose();
    expected.block(10, 0, 2, 12) += r.topRows(2);
    expected.block(10, 10, 2, 2) = -2.0 * mu / kT * Eigen::Matrix2d::Identity();
    const Eigen::MatrixXd PA = P * g.A;
    EXPECT_LT((PA + PA.transpose() - expected).cwiseAbs().maxCoeff(), 1e-12 * PA.cwiseAbs().maxCoeff()) << mu;
  }
  Eigen::VectorXd diag(12);
  diag << kKs, kKs, kKt, kKt, kM, kI, kMf, kMr, kKp, kMp, 0, 0;
  auto with_mu = [&](double mu) {
    Eigen::VectorXd d = diag;
    d.tail(2).setConstant(mu);
    return test_support::EnergyDissipationMax(g.A, d.asDiagonal());
  };
  EXPECT_LT(with_mu(kT / (4 * kCs)), 1e-12);
  EXPECT_LT(with_mu(2 * kT / (4 * kCs)), 1e-12);
  EXPECT_GT(with_mu(0.5 * kT / (4 * kCs)), 1e-4);  // below the bound the storage is too small
}

// Constant commands: f = u, the suspensions deflect by u/ks, the tyres and the seat carry nothing
// and nothing moves. Constant road velocities: a rigid motion, the seat moving with the body point
// under it (z_c' + x_p th') and undeflected.
TEST(HalfCarSeatLagsExample, StaticEquilibria) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::Vector2d u(1200.0, -300.0);
  const Eigen::VectorXd x = -g.A.partialPivLu().solve(g.B2 * u);
  EXPECT_NEAR(x(0), u(0) / kKs, 1e-12);
  EXPECT_NEAR(x(1), u(1) / kKs, 1e-12);
  EXPECT_LT(x.segment(2, 8).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(x(10), u(0), 1e-9);
  EXPECT_NEAR(x(11), u(1), 1e-9);
  const Eigen::Vector2d w(0.2, 0.5);
  const Eigen::VectorXd y = -g.A.partialPivLu().solve(g.B1 * w);
  const double heave = (kB * w(0) + kA * w(1)) / (kA + kB), pitch = (w(0) - w(1)) / (kA + kB);
  EXPECT_LT(y.head(4).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(y(4), heave, 1e-12);
  EXPECT_NEAR(y(5), pitch, 1e-12);
  EXPECT_NEAR(y(6), w(0), 1e-12);
  EXPECT_NEAR(y(7), w(1), 1e-12);
  EXPECT_NEAR(y(8), 0.0, 1e-13);
  EXPECT_NEAR(y(9), heave + kXp * pitch, 1e-12);
  EXPECT_LT(y.tail(2).cwiseAbs().maxCoeff(), 1e-9);
}

// The file designs. With D12 = 0 the minimal gamma is an infimum of ever larger gains, which make
// the lags arbitrarily fast: it is the optimum of the same car with instantaneous actuators
// (x without f, u = f: B2 = the f columns of A, D12 = the f columns of C1, full column rank),
// which the Riccati test (../synth/riccati_reference.h) gives exactly. No lagged gain does better
// (its loop is a dynamic full-information controller of that car), so the certified gamma is
// never below it, and the BRL reaches it within 0.1 %.
TEST(HalfCarSeatLagsExample, BrlMinGammaIsTheOptimumWithoutLags) {
  const test_support::TestTempDir dir;
  const test_support::BrlMinGammaRun run =
      test_support::RunBrlMinGamma(dir, std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car_seat_lags.toml");
  const Config& c = File();
  const Eigen::MatrixXd& A = c.plant.dynamics.A;
  const synth::Plant instant{A.topLeftCorner(10, 10), c.plant.dynamics.B1.topRows(10), A.topRightCorner(10, 2),
                             c.plant.performance.C.leftCols(10), c.plant.performance.C.rightCols(2)};
  ASSERT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(instant.D12).rank(), 2);
  const double optimum = synth::testing::RiccatiOptimalGamma(instant, 1e-7);
  EXPECT_EQ(run.code, 0);
  EXPECT_TRUE(run.certified);
  EXPECT_GT(run.certificate_margin, 0.0);
  EXPECT_GE(run.gamma, optimum * (1 - 1e-6));
  EXPECT_LT(run.gamma, optimum * (1 + 1e-3));
  // The default --solver auto: CSDP at 12 states when the build has it (the file says so).
  EXPECT_EQ(run.backend, synth::BackendAvailable(synth::Backend::kCsdp) ? "csdp" : "barrier");
}

// --solver auto resolves by the plant's state count (kAutoSdpStates); a named backend is kept.
TEST(HalfCarSeatLagsExample, AutoSolverIsCsdpFromEightStatesAndTheBarrierBelowIt) {
  const bool csdp = synth::BackendAvailable(synth::Backend::kCsdp);
  ASSERT_EQ(kAutoSdpStates, 8);
  EXPECT_EQ(AutoBackend(8), csdp ? synth::Backend::kCsdp : synth::Backend::kBarrier);
  EXPECT_EQ(AutoBackend(12), csdp ? synth::Backend::kCsdp : synth::Backend::kBarrier);
  EXPECT_EQ(AutoBackend(30), csdp ? synth::Backend::kCsdp : synth::Backend::kBarrier);
  EXPECT_EQ(AutoBackend(7), synth::Backend::kBarrier);
  EXPECT_EQ(AutoBackend(4), synth::Backend::kBarrier);
  SolverSettings s;
  EXPECT_EQ(s.solver, "auto");
  EXPECT_EQ(MakeDesignOptions(File(), s).backend, AutoBackend(12));
  const Config qc = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/quarter_car.toml");
  EXPECT_EQ(MakeDesignOptions(qc, s).backend, synth::Backend::kBarrier);
  s.solver = "barrier";
  EXPECT_EQ(MakeDesignOptions(File(), s).backend, synth::Backend::kBarrier);
  s.solver = "ipopt";
  EXPECT_EQ(MakeDesignOptions(File(), s).backend, synth::Backend::kIpopt);
  s.solver = "Auto";
  EXPECT_THROW(MakeDesignOptions(File(), s), UsageError);
}

}  // namespace
}  // namespace tausynth::contract
