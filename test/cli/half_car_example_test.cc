// data/examples/half_car.toml, loaded through the config parser, against an independent
// derivation: the plant assembled again from the car's energies (../common/lagrange_plant.h;
// the file was written from Newton's equations), the textbook mass, damping and stiffness
// matrices in absolute coordinates, energy dissipation, and static equilibria.
#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "../common/brl_min_gamma_run.h"
#include "../common/lagrange_plant.h"
#include "../synth/riccati_reference.h"
#include "tausynth/contract/config.h"

namespace tausynth::contract {
namespace {

using test_support::LagrangePlant;
using test_support::RowRelDiff;

// The parameters the file states in its header (SI).
constexpr double kM = 1200.0, kI = 2100.0, kMf = 100.0, kMr = 100.0;
constexpr double kKs = 20000.0, kCs = 1500.0, kKt = 190000.0, kA = 1.2, kB = 1.4;

const Config& File() {
  static const Config c = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car.toml");
  return c;
}

// q = [z_c, th, z_uf, z_ur] (th nose up); s = [d_sf, d_sr, d_tf, d_tr]: the file's x is [s; q'].
LagrangePlant HalfCar() {
  LagrangePlant p;
  p.mass = Eigen::Vector4d(kM, kI, kMf, kMr).asDiagonal();
  p.J.resize(4, 4);
  p.J << 1, kA, -1, 0,   // d_sf = z_c + a th - z_uf
         1, -kB, 0, -1,  // d_sr = z_c - b th - z_ur
         0, 0, 1, 0,     // d_tf = z_uf - r_f
         0, 0, 0, 1;     // d_tr = z_ur - r_r
  p.R = Eigen::MatrixXd::Zero(4, 2);
  p.R(2, 0) = -1.0;
  p.R(3, 1) = -1.0;
  p.E = Eigen::MatrixXd::Identity(4, 4);
  p.stiffness = Eigen::Vector4d(kKs, kKs, kKt, kKt);
  p.damping = Eigen::Vector4d(kCs, kCs, 0, 0);
  p.act = {0, 1};
  return p;
}

// Rows of x -> suspension deflection rate, front and rear.
Eigen::MatrixXd SuspensionRates() {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(2, 8);
  r(0, 4) = 1, r(0, 5) = kA, r(0, 6) = -1;
  r(1, 4) = 1, r(1, 5) = -kB, r(1, 7) = -1;
  return r;
}

TEST(HalfCarExample, SizesAndType) {
  const Config& c = File();
  EXPECT_EQ(c.plant.type, "matrices");
  EXPECT_EQ(c.plant.dynamics.n(), 8);
  EXPECT_EQ(c.plant.dynamics.p(), 2);
  EXPECT_EQ(c.plant.dynamics.m(), 2);
  EXPECT_EQ(c.plant.performance.C.rows(), 6);
  EXPECT_EQ(c.plant.performance.D.rows(), 6);
  EXPECT_EQ(c.plant.performance.D.cols(), 2);
  EXPECT_FALSE(c.gain.has_value());
}

// The second assembly, entry by entry, with the identity state permutation (x = [s; q']).
TEST(HalfCarExample, EqualsTheLagrangeAssembly) {
  const LagrangePlant p = HalfCar();
  Eigen::MatrixXd A, B1, B2;
  p.Assemble(&A, &B1, &B2);
  // z = [z_c'', th'', 21 d_sf, 21 d_sr, 42 d_tf, 42 d_tr].
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(6, 8), D12 = Eigen::MatrixXd::Zero(6, 2);
  C1.row(0) = A.row(4), D12.row(0) = B2.row(4);
  C1.row(1) = A.row(5), D12.row(1) = B2.row(5);
  for (int i = 0; i < 4; ++i) C1(2 + i, i) = i < 2 ? 21.0 : 42.0;
  const Config& c = File();
  EXPECT_LT(RowRelDiff(c.plant.dynamics.A, A), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B1, B1), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B2, B2), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.performance.C, C1), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.performance.D, D12), 1e-13);
  // The accelerations depend on the force: D12 has the heave row [1/M, 1/M] and the pitch row
  // [a/I, -b/I], so D12 has full column rank (a regular H-inf problem).
  EXPECT_NEAR(c.plant.performance.D(0, 0), 1.0 / kM, 1e-15);
  EXPECT_NEAR(c.plant.performance.D(1, 1), -kB / kI, 1e-15);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(c.plant.performance.D).rank(), 2);
}

// The textbook half car in absolute coordinates q = [z_c, th, z_uf, z_ur] (road fixed):
// M q'' + C q' + K q = 0 has the eigenvalues of the file's A.
TEST(HalfCarExample, PolesAreThoseOfTheTextbookMassDampingStiffness) {
  Eigen::Matrix4d M = Eigen::Vector4d(kM, kI, kMf, kMr).asDiagonal(), K, C;
  K << 2 * kKs, (kA - kB) * kKs, -kKs, -kKs,
       (kA - kB) * kKs, (kA * kA + kB * kB) * kKs, -kA * kKs, kB * kKs,
       -kKs, -kA * kKs, kKs + kKt, 0,
       -kKs, kB * kKs, 0, kKs + kKt;
  C << 2 * kCs, (kA - kB) * kCs, -kCs, -kCs,
       (kA - kB) * kCs, (kA * kA + kB * kB) * kCs, -kA * kCs, kB * kCs,
       -kCs, -kA * kCs, kCs, 0,
       -kCs, kB * kCs, 0, kCs;
  const Eigen::VectorXcd expected = test_support::SecondOrderEigenvalues(M, C, K);
  const Eigen::VectorXcd poles = File().plant.dynamics.A.eigenvalues();
  EXPECT_LT(test_support::EigenvalueSetDistance(poles, expected), 1e-10);
  EXPECT_LT(poles.real().maxCoeff(), -0.5);  // the passive car is stable (slowest: -0.94 1/s)
  // Wheel hop near sqrt((ks + kt)/m_u) (body nearly still), body modes near the series spring
  // sqrt(2 ks kt/(ks + kt)/M) (not exact: heave and pitch couple through a ks != b ks).
  const double hop = std::sqrt((kKs + kKt) / kMf), body = std::sqrt(2 * kKs * kKt / (kKs + kKt) / kM);
  int near_hop = 0, near_body = 0;
  for (int i = 0; i < poles.size(); ++i) {
    near_hop += std::abs(std::abs(poles[i]) - hop) < 0.05 * hop;
    near_body += std::abs(std::abs(poles[i]) - body) < 0.10 * body;
  }
  EXPECT_EQ(near_hop, 4);
  EXPECT_EQ(near_body, 4);
}

// Energy ½ xᵀ P x with P = diag(ks, ks, kt, kt, M, I, m_f, m_r): with w = u = 0 it decreases at
// the dampers' rate only, P A + Aᵀ P = -2 cs (r_fᵀ r_f + r_rᵀ r_r), r the suspension deflection
// rates; the actuators' power is u·(r x) (P B2 = rᵀ) and the road's -kt d_t·w.
TEST(HalfCarExample, EnergyIsDissipatedByTheDampersAlone) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  Eigen::VectorXd diag(8);
  diag << kKs, kKs, kKt, kKt, kM, kI, kMf, kMr;
  const Eigen::MatrixXd P = diag.asDiagonal();
  const Eigen::MatrixXd r = SuspensionRates();
  const Eigen::MatrixXd dissipation = -2.0 * kCs * r.transpose() * r;
  const Eigen::MatrixXd PA = P * g.A;
  EXPECT_LT((PA + PA.transpose() - dissipation).cwiseAbs().maxCoeff(), 1e-12 * PA.cwiseAbs().maxCoeff());
  EXPECT_LT((P * g.B2 - r.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::MatrixXd road = Eigen::MatrixXd::Zero(8, 2);
  road(2, 0) = road(3, 1) = -kKt;
  EXPECT_LT((P * g.B1 - road).cwiseAbs().maxCoeff(), 1e-12 * kKt);
  EXPECT_LT(test_support::EnergyDissipationMax(g.A, P), 1e-13);
  // Without the dampers' term the symmetric part would vanish: the check is not empty.
  EXPECT_GT(dissipation.cwiseAbs().maxCoeff(), 1000.0);
}

// Constant forces u (w = 0): x = -A⁻¹ B2 u. Body and wheels are in equilibrium only with zero
// suspension force, so ks d_s = u, the tyres carry nothing (d_t = 0) and nothing moves; the
// pitch angle, (z_c + a th) - (z_c - b th) = (d_sf + d_tf) - (d_sr + d_tr) on a flat road, is
// (u_f - u_r)/(ks (a + b)): none for equal forces.
TEST(HalfCarExample, ConstantActuatorForcesOnlyDeflectTheSuspensions) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::MatrixXd x_per_u = -g.A.partialPivLu().solve(g.B2);
  for (const Eigen::Vector2d u : {Eigen::Vector2d(1000.0, 1000.0), Eigen::Vector2d(1500.0, -500.0)}) {
    const Eigen::VectorXd x = x_per_u * u;
    EXPECT_NEAR(x(0), u(0) / kKs, 1e-12);
    EXPECT_NEAR(x(1), u(1) / kKs, 1e-12);
    EXPECT_NEAR(x(2), 0.0, 1e-14);
    EXPECT_NEAR(x(3), 0.0, 1e-14);
    EXPECT_LT(x.tail(4).cwiseAbs().maxCoeff(), 1e-12);
    const double pitch = ((x(0) + x(2)) - (x(1) + x(3))) / (kA + kB);
    EXPECT_NEAR(pitch, (u(0) - u(1)) / (kKs * (kA + kB)), 1e-13);
  }
}

// Constant road velocities: the car follows the road rigidly, with no deflection, wheel speeds w,
// pitch rate (w_f - w_r)/(a + b) and heave rate (b w_f + a w_r)/(a + b) at the CoM.
TEST(HalfCarExample, ConstantRoadVelocitiesMoveTheCarRigidly) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::Vector2d w(0.3, -0.1);
  const Eigen::VectorXd x = -g.A.partialPivLu().solve(g.B1 * w);
  EXPECT_LT(x.head(4).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(x(4), (kB * w(0) + kA * w(1)) / (kA + kB), 1e-12);
  EXPECT_NEAR(x(5), (w(0) - w(1)) / (kA + kB), 1e-12);
  EXPECT_NEAR(x(6), w(0), 1e-12);
  EXPECT_NEAR(x(7), w(1), 1e-12);
}

// The file designs: the BRL minimal gamma (no delay) is certified and is the Riccati optimum of
// the full-information problem (../synth/riccati_reference.h; D12 has full column rank, so the
// reference is exact to 1e-7): never below it (that would be a false certificate), within 0.1 %.
TEST(HalfCarExample, BrlMinGammaIsTheRiccatiOptimum) {
  const test_support::TestTempDir dir;
  const test_support::BrlMinGammaRun run =
      test_support::RunBrlMinGamma(dir, std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car.toml");
  const sim::DelayedPlant& g = File().plant.dynamics;
  const synth::Plant plant{g.A, g.B1, g.B2, File().plant.performance.C, File().plant.performance.D};
  const double optimum = synth::testing::RiccatiOptimalGamma(plant, 1e-7);
  EXPECT_EQ(run.code, 0);
  EXPECT_TRUE(run.certified);
  EXPECT_GT(run.certificate_margin, 0.0);
  EXPECT_GE(run.gamma, optimum * (1 - 1e-6));
  EXPECT_LT(run.gamma, optimum * (1 + 1e-3));
  EXPECT_LT(optimum, 15.0);  // the passive car's norm is 15.18: control helps
}

}  // namespace
}  // namespace tausynth::contract
