// data/examples/full_car_lags.toml, loaded through the config parser, against an independent
// derivation: the plant assembled again from its energies (../common/lagrange_plant.h; the file
// was written from Newton's equations), the exact split of the symmetric car into a heave-pitch
// half car and a roll system, the road-plane (no warp) assumption against the model that keeps
// the road warp, energy dissipation, and static equilibria.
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
constexpr double kM = 1500.0, kIy = 2500.0, kIx = 500.0, kMu = 40.0;
constexpr double kKs = 25000.0, kCs = 1500.0, kKt = 200000.0, kA = 1.2, kB = 1.5, kTrack = 1.5, kT = 0.020;

const Config& File() {
  static const Config c = LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/full_car_lags.toml");
  return c;
}

// Corners FL, FR, RL, RR: G = [1, x_i, y_i] maps (heave, pitch, roll) to corner heights.
Eigen::Matrix<double, 4, 3> Corners() {
  Eigen::Matrix<double, 4, 3> G;
  G << 1, kA, kTrack / 2,
       1, kA, -kTrack / 2,
       1, -kB, kTrack / 2,
       1, -kB, -kTrack / 2;
  return G;
}
const Eigen::Vector4d kWarp(1, -1, -1, 1);  // the road twist no rigid body follows

// q = [z_c, th, ph, z_FL, z_FR, z_RL, z_RR]. Position states s: with road_plane, the file's
// [d_s (4), h, dth, dph] (body over the road plane fitted by least squares); without, the model
// that keeps the warp: s = [d_s (4), d_t (4)], each tyre on its own road velocity. Order
// [s; q'; f], the file's order for the road-plane model.
LagrangePlant FullCar(bool road_plane) {
  const Eigen::Matrix<double, 4, 3> G = Corners();
  LagrangePlant p;
  Eigen::VectorXd mass(7);
  mass << kM, kIy, kIx, kMu, kMu, kMu, kMu;
  p.mass = mass.asDiagonal();
  const int ns = road_plane ? 7 : 8;
  p.J = Eigen::MatrixXd::Zero(ns, 7);
  p.J.topLeftCorner(4, 3) = G;  // d_si = z_c + x_i th + y_i ph - z_i
  p.J.topRightCorner(4, 4) = -Eigen::Matrix4d::Identity();
  p.R = Eigen::MatrixXd::Zero(ns, 4);
  p.E = Eigen::MatrixXd::Zero(8, ns);  // elongations [d_s; d_t]
  p.E.topLeftCorner(4, 4).setIdentity();
  if (road_plane) {
    p.J.block(4, 0, 3, 3).setIdentity();  // h' = z_c' - (road), dth' = th' - ..., dph' = ph' - ...
    p.R.bottomRows(3) = -(G.transpose() * G).inverse() * G.transpose();  // least-squares plane
    p.E.block(4, 0, 4, 4) = -Eigen::Matrix4d::Identity();                  // d_t = G [h dth dph] - d_s
    p.E.block(4, 4, 4, 3) = G;
  } else {
    p.J.block(4, 3, 4, 4).setIdentity();  // d_ti' = z_i' - w_i
    p.R.bottomRows(4) = -Eigen::Matrix4d::Identity();
    p.E.block(4, 4, 4, 4).setIdentity();
  }
  p.stiffness.resize(8);
  p.stiffness << kKs, kKs, kKs, kKs, kKt, kKt, kKt, kKt;
  p.damping.resize(8);
  p.damping << kCs, kCs, kCs, kCs, 0, 0, 0, 0;
  p.act = {0, 1, 2, 3};
  p.lag_s = kT;
  return p;
}

// z = [z_c'', th'', ph'', 21 d_s (4), 42 d_t (4)] of an assembled model.
void Performance(const LagrangePlant& p, const Eigen::MatrixXd& A, Eigen::MatrixXd* C1) {
  const int ns = p.ns();
  *C1 = Eigen::MatrixXd::Zero(11, p.n());
  C1->topRows(3) = A.middleRows(ns, 3);
  C1->block(3, 0, 8, ns) = p.E;
  C1->middleRows(3, 4) *= 21.0;
  C1->middleRows(7, 4) *= 42.0;
}

TEST(FullCarLagsExample, SizesAndType) {
  const Config& c = File();
  EXPECT_EQ(c.plant.type, "matrices");
  EXPECT_EQ(c.plant.dynamics.n(), 18);
  EXPECT_EQ(c.plant.dynamics.p(), 4);
  EXPECT_EQ(c.plant.dynamics.m(), 4);
  EXPECT_EQ(c.plant.performance.C.rows(), 11);
  EXPECT_EQ(c.plant.performance.D.rows(), 11);
}

// The second assembly, entry by entry, with the identity state permutation.
TEST(FullCarLagsExample, EqualsTheLagrangeAssembly) {
  const LagrangePlant p = FullCar(true);
  Eigen::MatrixXd A, B1, B2, C1;
  p.Assemble(&A, &B1, &B2);
  Performance(p, A, &C1);
  const Config& c = File();
  EXPECT_LT(RowRelDiff(c.plant.dynamics.A, A), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B1, B1), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.dynamics.B2, B2), 1e-13);
  EXPECT_LT(RowRelDiff(c.plant.performance.C, C1), 1e-13);
  EXPECT_EQ(c.plant.performance.D.cwiseAbs().maxCoeff(), 0.0);  // through the lags
}

// Left-right symmetry splits the car exactly. Symmetric motions (heave, pitch, each axle's wheels
// together) are a half car with M, I_y and per axle 2 m_u, 2 ks, 2 cs, 2 kt; antisymmetric ones
// (roll ph, each axle's wheels opposite, z_FL = -z_FR = d_f) have kinetic energy
// ½ (I_x ph'² + 2 m_u d_f'² + 2 m_u d_r'²) and potential ks ((t/2) ph - d_f)² + ks ((t/2) ph - d_r)²
// + kt (d_f² + d_r²). Their 8 + 6 poles and the four lags -1/T are the file's 18.
TEST(FullCarLagsExample, PolesSplitIntoHeavePitchRollAndLags) {
  auto half = [](double s, double t) {
    Eigen::Matrix4d K;
    K << 2 * s, (kA - kB) * s, -s, -s,
         (kA - kB) * s, (kA * kA + kB * kB) * s, -kA * s, kB * s,
         -s, -kA * s, s + t, 0,
         -s, kB * s, 0, s + t;
    return K;
  };
  const Eigen::Matrix4d Ms = Eigen::Vector4d(kM, kIy, 2 * kMu, 2 * kMu).asDiagonal();
  const Eigen::VectorXcd sym = test_support::SecondOrderEigenvalues(Ms, half(2 * kCs, 0), half(2 * kKs, 2 * kKt));
  auto roll = [](double s, double t) {
    Eigen::Matrix3d K;
    K << s * kTrack * kTrack, -s * kTrack, -s * kTrack,
         -s * kTrack, 2 * (s + t), 0,
         -s * kTrack, 0, 2 * (s + t);
    return K;
  };
  const Eigen::Matrix3d Ma = Eigen::Vector3d(kIx, 2 * kMu, 2 * kMu).asDiagonal();
  const Eigen::VectorXcd anti = test_support::SecondOrderEigenvalues(Ma, roll(kCs, 0), roll(kKs, kKt));
  Eigen::VectorXcd expected(18);
  expected << sym, anti, Eigen::VectorXcd::Constant(4, -1.0 / kT);
  const Eigen::VectorXcd poles = File().plant.dynamics.A.eigenvalues();
  EXPECT_LT(test_support::EigenvalueSetDistance(poles, expected), 1e-9);
  EXPECT_LT(poles.real().maxCoeff(), -1.0);
  // The warp wheel mode: the body does not move, each wheel on ks + kt with cs: its damping ratio
  // is cs / (2 sqrt((ks + kt) m_u)) exactly, with |lambda| = sqrt((ks + kt)/m_u).
  const std::complex<double> warp(-kCs / (2 * kMu), std::sqrt((kKs + kKt) / kMu - std::pow(kCs / (2 * kMu), 2)));
  double nearest = INFINITY;
  for (int i = 0; i < poles.size(); ++i) nearest = std::min(nearest, std::abs(poles[i] - warp));
  EXPECT_LT(nearest, 1e-9 * std::abs(warp));
}

// The road-plane assumption, checked against the model that keeps the warp (19 states).
// (1) That model has an eigenvalue 0 whose left eigenvector is the warp of the total corner
// deflections, l = [kWarp, kWarp, 0, ...]: l A = 0, l B2 = 0, l B1 = -kWarp. The road's twist
// integrates, no actuator reaches it, nothing stabilises that plant.
// (2) The file ignores the warp part of w (B1 kWarp = 0) and (3) otherwise is the same car: the
// frequency responses w -> z for every untwisted road (w = G c) and u -> z agree.
TEST(FullCarLagsExample, RoadPlaneIsExactForUntwistedRoads) {
  const LagrangePlant full = FullCar(false);
  Eigen::MatrixXd A, B1, B2, C1;
  full.Assemble(&A, &B1, &B2);
  Performance(full, A, &C1);
  ASSERT_EQ(A.rows(), 19);
  Eigen::RowVectorXd l = Eigen::RowVectorXd::Zero(19);
  l.head(4) = kWarp.transpose();
  l.segment(4, 4) = kWarp.transpose();
  EXPECT_LT((l * A).cwiseAbs().maxCoeff(), 1e-12 * A.cwiseAbs().maxCoeff());
  EXPECT_EQ((l * B2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((l * B1 + kWarp.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::VectorXcd ev = A.eigenvalues();
  EXPECT_LT(ev.cwiseAbs().minCoeff(), 1e-9);

  const Config& c = File();
  const sim::DelayedPlant& g = c.plant.dynamics;
  EXPECT_LT((g.B1 * kWarp).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(g.B1).rank(), 3);
  const Eigen::Matrix<double, 4, 3> G = Corners();
  for (const double omega : {0.3, 3.0, 8.0, 30.0, 75.0, 300.0}) {
    const std::complex<double> s(0.0, omega);
    auto response = [&](const Eigen::MatrixXd& Am, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C) {
      const Eigen::MatrixXcd sI_A = s * Eigen::MatrixXcd::Identity(Am.rows(), Am.cols()) - Am.cast<std::complex<double>>();
      return Eigen::MatrixXcd(C.cast<std::complex<double>>() * sI_A.partialPivLu().solve(B.cast<std::complex<double>>()));
    };
    const Eigen::MatrixXcd road_file = response(g.A, g.B1 * G, c.plant.performance.C);
    const Eigen::MatrixXcd road_full = response(A, B1 * G, C1);
    EXPECT_LT((road_file - road_full).cwiseAbs().maxCoeff(), 1e-10 * road_full.cwiseAbs().maxCoeff()) << omega;
    const Eigen::MatrixXcd act_file = response(g.A, g.B2, c.plant.performance.C);
    const Eigen::MatrixXcd act_full = response(A, B2, C1);
    EXPECT_LT((act_file - act_full).cwiseAbs().maxCoeff(), 1e-10 * act_full.cwiseAbs().maxCoeff()) << omega;
    // With the warp, the kept model's response grows like 1/omega at low frequency: the
    // integrator the road plane removes.
    if (omega == 0.3) {
      const Eigen::MatrixXcd twist = response(A, B1 * kWarp, C1);
      EXPECT_GT(twist.cwiseAbs().maxCoeff() * omega, 0.5);
    }
  }
}

// Energy ½ xᵀ P x with the potential ½ ks |d_s|² + ½ kt |d_t|² (d_t = G [h dth dph] - d_s), the
// kinetic energy and mu |f|²/2: P A + Aᵀ P is -2 cs Σ r_iᵀ r_i on the mechanics (r_i the
// suspension rate of corner i), rᵀ between mechanics and forces, -2 mu/T on the forces; it is
// negative semidefinite iff mu >= T/(4 cs).
TEST(FullCarLagsExample, EnergyWithTheLaggedActuatorsIsDissipated) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::Matrix<double, 4, 3> G = Corners();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(4, 18), dt = Eigen::MatrixXd::Zero(4, 18);
  for (int i = 0; i < 4; ++i) {
    r.block(i, 7, 1, 3) = G.row(i);  // z_c' + x_i th' + y_i ph'
    r(i, 10 + i) = -1.0;             // - z_i'
    dt.block(i, 4, 1, 3) = G.row(i);
    dt(i, i) = -1.0;
  }
  auto energy = [&](double mu) {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(18, 18);
    P.topLeftCorner(4, 4) = kKs * Eigen::Matrix4d::Identity();
    P += kKt * dt.transpose() * dt;
    Eigen::VectorXd kin(7);
    kin << kM, kIy, kIx, kMu, kMu, kMu, kMu;
    P.block(7, 7, 7, 7) = kin.asDiagonal();
    P.block(14, 14, 4, 4) = mu * Eigen::Matrix4d::Identity();
    return P;
  };
  const double mu0 = kT / (4 * kCs);
  for (const double mu : {1.0, mu0}) {
    const Eigen::MatrixXd P = energy(mu);
    Eigen::MatrixXd expected = -2.0 * kCs * r.transpose() * r;
    expected.block(0, 14, 18, 4) += r.transpose();
    expected.block(14, 0, 4, 18) += r;
    expected.block(14, 14, 4, 4) = -2.0 * mu / kT * Eigen::Matrix4d::Identity();
    const Eigen::MatrixXd PA = P * g.A;
    EXPECT_LT((PA + PA.transpose() - expected).cwiseAbs().maxCoeff(), 1e-12 * PA.cwiseAbs().maxCoeff()) << mu;
  }
  EXPECT_LT(test_support::EnergyDissipationMax(g.A, energy(mu0)), 1e-12);
  EXPECT_LT(test_support::EnergyDissipationMax(g.A, energy(3 * mu0)), 1e-12);
  EXPECT_GT(test_support::EnergyDissipationMax(g.A, energy(0.5 * mu0)), 1e-4);
}

// Constant commands u: f = u and the body is in equilibrium, so the four corner forces F are a
// warp pattern F = lambda kWarp (no net force, pitch or roll moment). F = u - ks d_s,
// kt d_t = -F, and the corner deflections d_s + d_t must lie in the body's plane (warp-free):
// lambda = kWarp·u / (4 (1 + ks/kt)). Equal forces: lambda = 0, d_s = u/ks, tyres unloaded, no
// pitch or roll of the body.
TEST(FullCarLagsExample, ConstantCommandsLoadTheTyresOnlyInWarp) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::Matrix<double, 4, 3> G = Corners();
  const Eigen::MatrixXd x_per_u = -g.A.partialPivLu().solve(g.B2);
  for (const Eigen::Vector4d u : {Eigen::Vector4d(800, 800, 800, 800), Eigen::Vector4d(1000, 0, 0, 0),
                                  Eigen::Vector4d(300, -700, 1100, 250)}) {
    const Eigen::VectorXd x = x_per_u * u;
    const double lambda = kWarp.dot(u) / (4 * (1 + kKs / kKt));
    const Eigen::Vector4d d_s = (u - lambda * kWarp) / kKs, d_t = -lambda * kWarp / kKt;
    EXPECT_LT((x.head(4) - d_s).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((G * x.segment(4, 3) - x.head(4) - d_t).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(x.segment(7, 7).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((x.tail(4) - u).cwiseAbs().maxCoeff(), 1e-8);
    if (u(0) == u(1) && u(1) == u(2) && u(2) == u(3)) {
      EXPECT_NEAR(x(4), u(0) / kKs, 1e-12);  // the body rises by u/ks over the road
      EXPECT_NEAR(x(5), 0.0, 1e-13);
      EXPECT_NEAR(x(6), 0.0, 1e-13);
    }
  }
}

// Constant velocities of a road plane (heave rate, pitch rate, roll rate c): a rigid motion with
// no deflection, the body at the road plane's rates and each wheel at its corner's velocity.
TEST(FullCarLagsExample, ConstantRoadPlaneVelocitiesMoveTheCarRigidly) {
  const sim::DelayedPlant& g = File().plant.dynamics;
  const Eigen::Matrix<double, 4, 3> G = Corners();
  const Eigen::Vector3d c(0.2, -0.05, 0.08);
  const Eigen::Vector4d w = G * c;
  const Eigen::VectorXd x = -g.A.partialPivLu().solve(g.B1 * w);
  EXPECT_LT(x.head(7).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((x.segment(7, 3) - c).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((x.segment(10, 4) - w).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(x.tail(4).cwiseAbs().maxCoeff(), 1e-9);
}

// The file designs. With D12 = 0 the minimal gamma is an infimum of ever larger gains, which make
// the lags arbitrarily fast: it is the optimum of the same car with instantaneous actuators
// (x without f, u = f). That car's D12 (the f columns of C1) has rank 3 < 4 (a warp pattern of
// forces moves no body acceleration), so the Riccati reference (../synth/riccati_reference.h)
// regularises it and is only close from above: the BRL gamma must agree within 0.1 %.
TEST(FullCarLagsExample, BrlMinGammaIsTheOptimumWithoutLags) {
  const test_support::TestTempDir dir;
  const test_support::BrlMinGammaRun run =
      test_support::RunBrlMinGamma(dir, std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/full_car_lags.toml");
  const Config& c = File();
  const Eigen::MatrixXd& A = c.plant.dynamics.A;
  const synth::Plant instant{A.topLeftCorner(14, 14), c.plant.dynamics.B1.topRows(14), A.topRightCorner(14, 4),
                             c.plant.performance.C.leftCols(14), c.plant.performance.C.rightCols(4)};
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(instant.D12).rank(), 3);
  const double optimum = synth::testing::RiccatiOptimalGamma(instant, 1e-7);
  EXPECT_EQ(run.code, 0);
  EXPECT_TRUE(run.certified);
  EXPECT_GT(run.certificate_margin, 0.0);
  EXPECT_LT(std::abs(run.gamma - optimum), 1e-3 * optimum) << run.gamma << " vs " << optimum;
}

}  // namespace
}  // namespace tausynth::contract
