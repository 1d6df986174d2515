// Theorem 1 (Eqs. 7, 8 ⇔ 27, 19) on the quarter car and the fixed-gain analysis (condition 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "quarter_car_plant.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

// ---------------------------------------------------------------------------------------------
// A second route to the certificate, written here and sharing no code with certificate.cc: from
// the returned (27)/(19) matrices (P, X, Y, Z, Q) and K, rebuild the paper's (7) and (8) in
// L = P⁻¹, V = K L, M = L X L, N = L Y L, W = L Q L, R = Z⁻¹, and prove every inequality by a
// Cholesky factorisation instead of eigenvalues.

using Eigen::MatrixXd;

MatrixXd Symmetrised(const MatrixXd& S) { return 0.5 * (S + S.transpose()); }

// S ≻ 0 by Cholesky. The factorisation runs on D S D, D = diag(S_ii^{-1/2}) (a congruence, so
// it exists exactly when S ≻ 0; the quarter car's blocks span many decades). pivot is the
// smallest diagonal entry of the factor, squared: dimensionless, in (0, 1], and an upper bound on
// λ_min(D S D). NaN pivot: a diagonal entry of S is not positive (S is not positive definite).
struct CholeskyProof {
  bool factored = false;
  double pivot = std::numeric_limits<double>::quiet_NaN();
};

// Below this pivot a factorisation is taken as round-off, not proof.
constexpr double kPivotFloor = 1e-10;

CholeskyProof ProvePositiveDefinite(const MatrixXd& S_in) {
  CholeskyProof r;
  const MatrixXd S = Symmetrised(S_in);
  if (S.rows() == 0 || !S.allFinite()) return r;
  Eigen::VectorXd d(S.rows());
  for (int i = 0; i < S.rows(); ++i) {
    if (!(S(i, i) > 0.0)) return r;
    d[i] = 1.0 / std::sqrt(S(i, i));
  }
  const Eigen::LLT<MatrixXd> llt(d.asDiagonal() * S * d.asDiagonal());
  if (llt.info() != Eigen::Success) return r;
  const double lmin = MatrixXd(llt.matrixL()).diagonal().minCoeff();
  r.pivot = lmin * lmin;
  r.factored = lmin > 0.0;
  return r;
}

bool Proven(const CholeskyProof& c) { return c.factored && c.pivot > kPivotFloor; }

MatrixXd SpdInverseByCholesky(const MatrixXd& S) {
  const Eigen::LLT<MatrixXd> llt(Symmetrised(S));
  EXPECT_EQ(llt.info(), Eigen::Success);
  return Symmetrised(llt.solve(MatrixXd::Identity(S.rows(), S.cols())));
}

// The (7)/(8) variables from the (27)/(19) ones, as the proof of Theorem 1 substitutes them.
struct LForm {
  MatrixXd L, R, W, M, N, V;
};

LForm FromEq27Variables(const MatrixXd& K, const MatrixMap& m) {
  LForm f;
  f.L = SpdInverseByCholesky(m.at("P"));
  f.V = K * f.L;
  f.M = Symmetrised(f.L * m.at("X") * f.L);
  f.N = f.L * m.at("Y") * f.L;
  f.W = Symmetrised(f.L * m.at("Q") * f.L);
  f.R = SpdInverseByCholesky(m.at("Z"));
  return f;
}

// A symmetric block matrix from its upper blocks (i ≤ j); a block of size 0 is dropped.
MatrixXd Assemble(const std::vector<int>& sizes,
                  const std::vector<std::tuple<int, int, MatrixXd>>& upper) {
  std::vector<int> off(sizes.size() + 1, 0);
  for (std::size_t b = 0; b < sizes.size(); ++b) off[b + 1] = off[b] + sizes[b];
  MatrixXd G = MatrixXd::Zero(off.back(), off.back());
  for (const auto& [i, j, B] : upper) {
    if (sizes[i] == 0 || sizes[j] == 0) continue;
    EXPECT_EQ(B.rows(), sizes[i]);
    EXPECT_EQ(B.cols(), sizes[j]);
    G.block(off[i], off[j], sizes[i], sizes[j]) = B;
    if (i != j) G.block(off[j], off[i], sizes[j], sizes[i]) = B.transpose();
  }
  return G;
}

// Eq. (7) of the paper, block rows (x, x(t−τ), w, ẋ, z); the w row is absent when B1 = 0 and the
// z row when C1 = D12 = 0 (pure stability).
MatrixXd PaperEq7(const Plant& pl, double gamma, double tau, const LForm& f) {
  const int n = pl.n();
  const bool has_w = pl.B1.size() > 0 && pl.B1.cwiseAbs().maxCoeff() > 0.0;
  const bool has_z = (pl.C1.size() > 0 && pl.C1.cwiseAbs().maxCoeff() > 0.0) ||
                     (pl.D12.size() > 0 && pl.D12.cwiseAbs().maxCoeff() > 0.0);
  const int p = has_w ? pl.p() : 0, q = has_z ? pl.q() : 0;
  const MatrixXd& A = pl.A;
  const MatrixXd& L = f.L;
  std::vector<std::tuple<int, int, MatrixXd>> b = {
      {0, 0, L * A.transpose() + A * L + tau * f.M + f.N + f.N.transpose() + f.W},
      {0, 1, pl.B2 * f.V - f.N},
      {0, 3, tau * L * A.transpose()},
      {1, 1, -f.W},
      {1, 3, tau * f.V.transpose() * pl.B2.transpose()},
      {3, 3, -tau * f.R},
  };
  if (p > 0) {
    b.push_back({0, 2, pl.B1});
    b.push_back({2, 2, -gamma * gamma * MatrixXd::Identity(p, p)});
    b.push_back({2, 3, tau * pl.B1.transpose()});
  }
  if (q > 0) {
    b.push_back({0, 4, L * pl.C1.transpose()});
    b.push_back({1, 4, f.V.transpose() * pl.D12.transpose()});
    b.push_back({4, 4, -MatrixXd::Identity(q, q)});
  }
  return Symmetrised(Assemble({n, n, p, n, q}, b));
}

// Eq. (8): [M N; Nᵀ L R⁻¹ L] ≻ 0.
MatrixXd PaperEq8(const LForm& f) {
  const int n = static_cast<int>(f.L.rows());
  return Symmetrised(Assemble({n, n}, {{0, 0, f.M}, {0, 1, f.N},
                                       {1, 1, f.L * SpdInverseByCholesky(f.R) * f.L}}));
}

struct SecondRoute {
  CholeskyProof eq7, eq8, eq19, P, Z, Q, L, R, W;
  double gain_consistency = std::numeric_limits<double>::quiet_NaN();  // of the stored V, L
  bool Passes() const {
    for (const CholeskyProof* c : {&eq7, &eq8, &eq19, &P, &Z, &Q, &L, &R, &W})
      if (!Proven(*c)) return false;
    return gain_consistency < 1e-6;
  }
};

SecondRoute CheckBySecondRoute(const Plant& p, const MatrixXd& K, double gamma, double tau,
                               const MatrixMap& m) {
  SecondRoute s;
  s.P = ProvePositiveDefinite(m.at("P"));
  s.Z = ProvePositiveDefinite(m.at("Z"));
  s.Q = ProvePositiveDefinite(m.at("Q"));
  const int n = p.n();
  s.eq19 = ProvePositiveDefinite(
      Assemble({n, n}, {{0, 0, m.at("X")}, {0, 1, m.at("Y")}, {1, 1, m.at("Z")}}));  // −(19) ≺ 0
  if (!s.P.factored || !s.Z.factored) return s;  // no L = P⁻¹, R = Z⁻¹ to form
  const LForm f = FromEq27Variables(K, m);
  s.L = ProvePositiveDefinite(f.L);
  s.R = ProvePositiveDefinite(f.R);
  s.W = ProvePositiveDefinite(f.W);
  s.eq7 = ProvePositiveDefinite(-PaperEq7(p, gamma, tau, f));  // (7) ≺ 0
  s.eq8 = ProvePositiveDefinite(PaperEq8(f));                  // −(8) ≺ 0
  // The returned gain is the paper's u = V L⁻¹ x, with the V and L stored in the certificate.
  const MatrixXd KL = m.at("V") * SpdInverseByCholesky(m.at("L"));
  s.gain_consistency = (K - KL).norm() / std::max(1.0, K.norm());
  return s;
}

void ExpectIndependentlyCertified(const Plant& p, const DesignResult& r) {
  for (const char* name : {"P", "X", "Y", "Z", "Q", "L", "R", "W", "M", "N", "V"})
    ASSERT_EQ(r.certificate.count(name), 1u) << name;
  const SecondRoute s = CheckBySecondRoute(p, r.K, r.gamma, r.tau_bar_s, r.certificate);
  const std::pair<const char*, const CholeskyProof*> all[] = {
      {"(7)", &s.eq7}, {"-(8)", &s.eq8}, {"-(19)", &s.eq19}, {"-P", &s.P}, {"-Z", &s.Z},
      {"-Q", &s.Q},   {"-L", &s.L},     {"-R", &s.R},       {"-W", &s.W}};
  for (const auto& [name, c] : all) {
    EXPECT_TRUE(c->factored) << name << " at gamma " << r.gamma << ", tau_bar " << r.tau_bar_s;
    EXPECT_GT(c->pivot, kPivotFloor) << name;
  }
  std::printf("second route at gamma %.6g, tau_bar %.6g s: smallest pivots (7) %.3g, -(8) %.3g, "
              "-(19) %.3g; K - V L^-1: %.2e\n",
              r.gamma, r.tau_bar_s, s.eq7.pivot, s.eq8.pivot, s.eq19.pivot, s.gain_consistency);
  EXPECT_LT(s.gain_consistency, 1e-6);
  // The (7)/(8) matrices stored next to (27)/(19) are those of the substitution.
  const LForm f = FromEq27Variables(r.K, r.certificate);
  const std::pair<const char*, const MatrixXd*> lform[] = {{"L", &f.L}, {"R", &f.R}, {"W", &f.W},
                                                          {"M", &f.M}, {"N", &f.N}, {"V", &f.V}};
  for (const auto& [name, mine] : lform) {
    const MatrixXd& stored = r.certificate.at(name);
    EXPECT_LT((stored - *mine).norm(), 1e-8 * mine->norm()) << name;
  }
  // And the library's own verdict, for the record.
  EXPECT_TRUE(r.certified);
}

// The same matrices offered at a clearly larger τ̄ or a smaller γ must be rejected by the same
// route: a check that accepted anything would pass ExpectIndependentlyCertified too. (On the
// quarter car (7) already fails at 1.05 τ̄, and at γ / 1.25 at the latest; the factors used are
// 1.5 and 0.8.)
void ExpectRejectedWhenPerturbed(const Plant& p, const DesignResult& r, double tau_factor,
                                 double gamma_factor) {
  const SecondRoute at_tau = CheckBySecondRoute(p, r.K, r.gamma, tau_factor * r.tau_bar_s, r.certificate);
  EXPECT_FALSE(Proven(at_tau.eq7)) << "(7) still holds at tau_bar x " << tau_factor << ", pivot "
                                   << at_tau.eq7.pivot;
  EXPECT_FALSE(at_tau.Passes());
  if (gamma_factor > 0.0) {
    const SecondRoute at_gamma =
        CheckBySecondRoute(p, r.K, gamma_factor * r.gamma, r.tau_bar_s, r.certificate);
    EXPECT_FALSE(Proven(at_gamma.eq7)) << "(7) still holds at gamma x " << gamma_factor
                                       << ", pivot " << at_gamma.eq7.pivot;
    EXPECT_FALSE(at_gamma.Passes());
  }
  // (8) and (19) do not involve τ̄ or γ.
  EXPECT_TRUE(Proven(at_tau.eq8));
  EXPECT_TRUE(Proven(at_tau.eq19));
}

TEST(Theorem1, QuarterCarGamma11Tau26msIsCertified) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.seed_gains.push_back(testing::ControllerI());  // the paper's gain as one start
  const DesignResult r = Design(p, "theorem1", 11.0, 0.026, o);
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GT(r.margin.raw, 0.0);
  EXPECT_GT(r.margin.relative, 0.0);
  ExpectIndependentlyCertified(p, r);
  ExpectRejectedWhenPerturbed(p, r, 1.5, 0.8);
}

// The NLP of DESIGN.md (Cholesky and slack factors, Eqs. 7, 8) in Ipopt, from the paper's gain,
// is certified at the same point, with a margin of the alternation's order. Ipopt ends this
// solve at its iteration limit (300), not at an optimum, so where it stands depends on the
// rounding of its path (measured: 0.41 of the alternation's margin): a factor of three.
TEST(Theorem1, QuarterCarGamma11Tau26msByTheIpoptNlp) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.brl_seed = false;
  o.seed_gains.push_back(testing::ControllerI());
  DesignOptions nlp = o;
  nlp.backend = Backend::kIpopt;
  const DesignResult a = Design(p, "theorem1", 11.0, 0.026, nlp);
  ASSERT_TRUE(a.certified) << a.summary.message;
  EXPECT_GT(a.summary.ipopt_iterations, 0);
  EXPECT_EQ(a.summary.backend, Backend::kIpopt);
  ExpectIndependentlyCertified(p, a);
  ExpectRejectedWhenPerturbed(p, a, 1.5, 0.8);
  const DesignResult b = Design(p, "theorem1", 11.0, 0.026, o);
  ASSERT_TRUE(b.certified) << b.summary.message;
  EXPECT_GT(a.margin.relative, b.margin.relative / 3.0);
  EXPECT_LT(a.margin.relative, 3.0 * b.margin.relative);
}

// The largest τ̄ the outer search needs: warm-started from the 26 ms design (a τ̄ continuation
// in one step), Theorem 1 certifies γ = 11 at τ̄ = 44 ms.
TEST(Theorem1, QuarterCarGamma11Tau44msIsCertifiedFromThe26msDesign) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.seed_gains.push_back(testing::ControllerI());
  const DesignResult r26 = Design(p, "theorem1", 11.0, 0.026, o);
  ASSERT_TRUE(r26.certified) << r26.summary.message;
  const DesignResult r = Design(p, "theorem1", 11.0, 0.044, o, &r26);
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_DOUBLE_EQ(r.tau_bar_s, 0.044);
  EXPECT_GT(r.margin.raw, 0.0);
  ExpectIndependentlyCertified(p, r);
  ExpectRejectedWhenPerturbed(p, r, 1.5, 0.8);
}

// Min γ at τ̄ = 26 ms: below the paper's γ = 11, and at most 8.7 (local optimum ≈ 8.66).
TEST(Theorem1, QuarterCarMinGammaAtTau26msIsAtMost8p7) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.random_starts = 0;
  o.seed_gains.push_back(testing::ControllerI());
  const DesignResult r26 = Design(p, "theorem1", 11.0, 0.026, o);
  ASSERT_TRUE(r26.certified) << r26.summary.message;
  const DesignResult g = DesignMinGamma(p, "theorem1", 0.026, o, &r26);
  ASSERT_TRUE(g.certified) << g.summary.message;
  EXPECT_LE(g.gamma, 8.7);
  EXPECT_GT(g.gamma, 5.0);  // above the delay-free BRL optimum (≈ 5.16): Theorem 1 is a bound
  ExpectIndependentlyCertified(p, g);
  ExpectRejectedWhenPerturbed(p, g, 1.5, 0.8);
}

TEST(FixedGain, ControllerIIsCertifiedAtGamma11Tau20ms) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = Certify(p, "fixed_gain", testing::ControllerI(), 11.0, 0.020, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_EQ(r.K, testing::ControllerI());
  ExpectIndependentlyCertified(p, r);
  ExpectRejectedWhenPerturbed(p, r, 1.5, 0.8);
}

// The published gain, at the published design point (the convex barrier solve; no stall).
TEST(FixedGain, ControllerIIsCertifiedAtGamma11Tau26ms) {
  const Plant p = testing::QuarterCarPlant();
  const DesignResult r = Certify(p, "fixed_gain", testing::ControllerI(), 11.0, 0.026, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  ExpectIndependentlyCertified(p, r);
  ExpectRejectedWhenPerturbed(p, r, 1.5, 0.8);
}

// The fixed-gain analysis is convex (an LMI); its margin at the paper's gain is well positive at
// every τ̄ up to 26 ms and decreases with τ̄ (the feasible sets are nested: (27) at τ̄ and the
// same P, …, with Z scaled covers smaller τ̄). Min γ is certified below 11 at 26 ms.
TEST(FixedGain, ControllerIMarginIsPositiveAndDecreasingInTau) {
  const Plant p = testing::QuarterCarPlant();
  double previous = std::numeric_limits<double>::infinity();
  for (double tau : {0.005, 0.010, 0.015, 0.020, 0.026}) {
    const DesignResult r = Certify(p, "fixed_gain", testing::ControllerI(), 11.0, tau, DesignOptions());
    ASSERT_TRUE(r.certified) << tau << ": " << r.summary.message;
    EXPECT_GT(r.margin.raw, 0.0);
    EXPECT_LE(r.margin.raw, previous * (1.0 + 1e-6)) << tau;
    ExpectIndependentlyCertified(p, r);
    previous = r.margin.raw;
  }
  const DesignResult g = CertifyMinGamma(p, "fixed_gain", testing::ControllerI(), 0.026, DesignOptions());
  ASSERT_TRUE(g.certified) << g.summary.message;
  EXPECT_LT(g.gamma, 11.0);
  ExpectIndependentlyCertified(p, g);
  ExpectRejectedWhenPerturbed(p, g, 1.5, 0.8);
}

TEST(FixedGain, StateDelaySystemPureStability) {
  // ẋ = A x + A_d x(t − h): B2 = I, K = A_d, no B1, C1, D12 (γ plays no part). This classical
  // example is stable for every h below its exact delay margin 6.1726 s. With K fixed, (27), (19)
  // are the criterion of Moon et al. (2001) (Leibniz–Newton and the bound of Lemma B.1), whose
  // largest certified delay for this example is h̄ = 4.3589 s (= √19 to 5 digits).
  const double kBound = 4.3589;
  Plant p;
  p.A = Eigen::MatrixXd(2, 2);
  p.A << -2.0, 0.0, 0.0, -0.9;
  p.B2 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Ad(2, 2);
  Ad << -1.0, 0.0, -1.0, -1.0;
  const DesignResult r = Certify(p, "fixed_gain", Ad, 1.0, 0.5, DesignOptions());
  ASSERT_TRUE(r.certified) << r.summary.message;
  EXPECT_GT(r.margin.raw, 0.0);
  // No false certificate: the second route agrees, and rejects the same matrices at twice the
  // delay and beyond the bound (where no matrices can satisfy (7)).
  ExpectIndependentlyCertified(p, r);
  ExpectRejectedWhenPerturbed(p, r, 2.0, 0.0);
  ExpectRejectedWhenPerturbed(p, r, 1.05 * kBound / 0.5, 0.0);

  // The margin is positive just below the bound and not positive just above it (0.1 % either
  // side: the margin falls by about 2.8e-4 per second of h near the bound).
  const DesignResult below = Certify(p, "fixed_gain", Ad, 1.0, kBound * (1 - 1e-3), DesignOptions());
  const DesignResult above = Certify(p, "fixed_gain", Ad, 1.0, kBound * (1 + 1e-3), DesignOptions());
  std::printf("Moon et al. bound: margin %.4g at %.5f s, %.4g at %.5f s\n", below.margin.raw,
              below.tau_bar_s, above.margin.raw, above.tau_bar_s);
  ASSERT_TRUE(below.certified) << below.summary.message;
  EXPECT_GT(below.margin.raw, 0.0);
  EXPECT_LT(below.margin.raw, r.margin.raw);
  ExpectIndependentlyCertified(p, below);
  EXPECT_FALSE(above.certified);
  EXPECT_LT(above.margin.raw, 0.0);
  EXPECT_FALSE(CheckBySecondRoute(p, above.K, above.gamma, above.tau_bar_s, above.certificate).Passes());

  // The bound is below the exact delay margin that the validator (sim) computes for this loop.
  sim::DelayedPlant g;
  g.A = p.A;
  g.B1 = Eigen::MatrixXd::Zero(2, 1);
  g.B2 = p.B2;
  sim::DelayMarginOptions o;
  o.tau_max_s = 10.0;
  const sim::DelayMarginResult exact = sim::ComputeDelayMargin(g, Ad, o);
  ASSERT_TRUE(exact.summary.IsUsable()) << exact.summary.BriefReport();
  EXPECT_TRUE(exact.stable_at_zero);
  EXPECT_NEAR(exact.delay_margin_s, 6.1726, 1e-4);
  EXPECT_LT(kBound * (1 + 1e-3), exact.delay_margin_s);
}

TEST(FixedGain, DestabilisingGainIsNotCertified) {
  const Plant p = testing::QuarterCarPlant();
  Eigen::MatrixXd K = -testing::ControllerI() * 20.0;  // wrong sign, far too large
  DesignOptions o;
  o.random_starts = 0;
  o.ipopt.ipopt.max_iterations = 100;
  DesignResult r;
  ASSERT_NO_THROW(r = Certify(p, "fixed_gain", K, 11.0, 0.026, o));
  EXPECT_FALSE(r.certified);
  // A + B2 K is unstable, so (27) ≺ 0 with P ≻ 0 has no solution: the best margin is negative,
  // some check failed, and the second route rejects the returned matrices too.
  EXPECT_GT((p.A + p.B2 * K).eigenvalues().real().maxCoeff(), 0.0);
  EXPECT_LT(r.margin.raw, 0.0);
  bool some_check_failed = false;
  for (const CertificateCheck& c : r.checks) some_check_failed |= !c.passed;
  EXPECT_TRUE(some_check_failed);
  for (const char* name : {"P", "X", "Y", "Z", "Q", "L", "V"})
    ASSERT_EQ(r.certificate.count(name), 1u) << name;
  EXPECT_FALSE(CheckBySecondRoute(p, r.K, r.gamma, r.tau_bar_s, r.certificate).Passes());
}

TEST(Theorem1, InvalidCallsThrow) {
  const Plant p = testing::QuarterCarPlant();
  EXPECT_THROW(Design(p, "theorem1", 11.0, 0.0, DesignOptions()), std::invalid_argument);
  EXPECT_THROW(Certify(p, "fixed_gain", Eigen::MatrixXd::Ones(2, 4), 11.0, 0.02, DesignOptions()),
               std::invalid_argument);
  EXPECT_EQ(GetMethodInfo("fixed_gain").name, "fixed_gain");
  EXPECT_THROW(GetMethodInfo("lqr"), std::invalid_argument);
  EXPECT_THROW(Design(p, "lqr", 11.0, 0.02, DesignOptions()), std::invalid_argument);
}

}  // namespace
TEST(Theorem1, MinGammaAtSmallTauBarIsCertifiedAndNeverWorseThanAtTenTimesIt) {
  // At τ̄ = 10 µs and 100 µs the Jacobi-scaled blocks of (27) span many decades (X ~ 1e7,
  // Z ~ 1e5): a cold min-γ stalled at the first phase's γ = 10, and the relative round-off floor
  // of the former certificate rejected points the floating-point proof accepts. A Theorem 1
  // point is feasible at every smaller τ̄, so the answer may only improve as τ̄ decreases, and it
  // stays above the delay-free optimum 5.1602 (Riccati bisection, brl_test.cc).
  const Plant p = testing::QuarterCarPlant();
  const DesignOptions o;
  const DesignResult r4 = DesignMinGamma(p, "theorem1", 1e-4, o);
  const DesignResult r5 = DesignMinGamma(p, "theorem1", 1e-5, o);
  ASSERT_TRUE(r4.certified) << r4.certificate_message;
  ASSERT_TRUE(r5.certified) << r5.certificate_message;
  EXPECT_DOUBLE_EQ(r5.tau_bar_s, 1e-5);
  EXPECT_LE(r5.gamma, r4.gamma * (1.0 + 1e-9));
  EXPECT_LT(r5.gamma, 6.0);
  EXPECT_GT(r5.gamma, 5.16);
  // Re-checked from the matrices at 1e-5; the same matrices fail at a delay far beyond (3 s).
  const CertificateReport again = CheckTheorem1(p, r5.K, r5.gamma, 1e-5, r5.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << again.message;
  EXPECT_FALSE(CheckTheorem1(p, r5.K, r5.gamma, 3.0, r5.certificate, CertificateOptions()).certified);
  // The delayed loop is stable at 1e-5 (sim's exact margin of the gain).
  sim::DelayedPlant g;
  g.A = p.A;
  g.B1 = p.B1;
  g.B2 = p.B2;
  const sim::DelayMarginResult exact = sim::ComputeDelayMargin(g, r5.K, sim::DelayMarginOptions());
  ASSERT_TRUE(exact.summary.IsUsable()) << exact.summary.BriefReport();
  EXPECT_GT(exact.delay_margin_s, 1e-5);
}

}  // namespace
