// The catalogue of problems with known answers, run against every backend (Drake's style:
// backend × problem). Each problem carries its own check:
//  - BRL min γ on seeded random plants against an independent Riccati / Hamiltonian bisection:
//    no false certificate (the certified γ is achievable by the Riccati test), never below the
//    optimum, nothing certified at 0.97 γ*, and within 1 % of γ* except the known limits listed;
//  - Theorem 1 (K free, and K fixed) on the quarter car at the paper's point, and Theorem 1 at a
//    small τ̄ on random plants: every certificate re-checked, and a certified design's delay-free
//    loop checked by an independent Hamiltonian test of ‖T‖∞ ≤ γ and its γ against γ*.

#include <cmath>
#include <complex>
#include <map>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "quarter_car_plant.h"
#include "riccati_reference.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

// A seeded random stabilisable plant: n states, m inputs, D12 of full column rank.
Plant RandomPlant(int n, int m, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = N(*rng);
    return M;
  };
  Plant p;
  p.A = rnd(n, n);
  p.B1 = rnd(n, 1 + (n % 2));
  p.B2 = rnd(n, m);
  const int q = 2 + m;
  p.C1 = Eigen::MatrixXd::Zero(q, n);
  p.C1.topRows(2) = rnd(2, n);
  p.D12 = Eigen::MatrixXd::Zero(q, m);
  p.D12.bottomRows(m) = Eigen::MatrixXd::Identity(m, m) + 0.3 * rnd(m, m);
  p.D12.topRows(2) = 0.2 * rnd(2, m);  // a cross term C1ᵀD12 ≠ 0
  return p;
}

// The 20 plants of the catalogue, drawn in order from one seed.
const std::vector<Plant>& CataloguePlants() {
  static const std::vector<Plant> plants = [] {
    std::mt19937_64 rng(20240611);
    std::vector<Plant> v;
    for (int k = 0; k < 20; ++k) v.push_back(RandomPlant(2 + k % 5, 1 + (k / 5) % 2, &rng));
    return v;
  }();
  return plants;
}

// ‖C (sI − A)⁻¹ B‖∞ < γ for Hurwitz A, by the Hamiltonian test (no imaginary-axis eigenvalue of
// [A, BBᵀ/γ²; −CᵀC, −Aᵀ]), with D = 0. Independent of synth.
bool HinfBelow(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C, double gamma) {
  Eigen::EigenSolver<Eigen::MatrixXd> ea(A);
  if (!(ea.eigenvalues().real().maxCoeff() < 0.0)) return false;
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, B * B.transpose() / (gamma * gamma), -C.transpose() * C, -A.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  const double scale = 1.0 + H.cwiseAbs().maxCoeff();
  for (int i = 0; i < 2 * n; ++i)
    if (std::abs(es.eigenvalues()[i].real()) < 1e-9 * scale) return false;
  return true;
}

enum class Kind { kBrlMinGamma, kTheorem1, kFixedGain };

struct Problem {
  std::string name;
  Kind kind;
  int plant = -1;  // index into CataloguePlants(), −1 = the quarter car
  double gamma = 0.0;
  double tau_bar_s = 0.0;
};

struct Case {
  Backend backend;
  Problem problem;
};
// For readable failure messages.
void PrintTo(const Case& c, std::ostream* os) { *os << ToString(c.backend) << " " << c.problem.name; }

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  return ToString(info.param.backend) + "_" + info.param.problem.name;
}

// Known limits, measured: the certified minimal γ relative to γ* where it is not within 1 %
// (0 = not certified at all is allowed). Ipopt: plants 2, 13 and 14 stop early. The barrier has
// none: its plant 13 (γ* ≈ 280, an unstable mode that B2 nearly cannot reach, every feasible L
// near γ* nearly singular) was 1.7 γ* until the certificate and the solves used the Lyapunov
// coordinates (certificate.h).
const std::map<std::pair<Backend, int>, double>& KnownLimits() {
  static const std::map<std::pair<Backend, int>, double> m = {
      {{Backend::kIpopt, 2}, 1.2},
      {{Backend::kIpopt, 13}, 0.0},
      {{Backend::kIpopt, 14}, 2.0},
  };
  return m;
}

Plant PlantOf(const Problem& pr) { return pr.plant < 0 ? testing::QuarterCarPlant() : CataloguePlants()[pr.plant]; }

class Catalogue : public ::testing::TestWithParam<Case> {
 protected:
  DesignOptions Options() const {
    DesignOptions o;
    o.backend = GetParam().backend;
    return o;
  }
};

TEST_P(Catalogue, KnownAnswer) {
  const Backend backend = GetParam().backend;
  const Problem& pr = GetParam().problem;
  const Plant p = PlantOf(pr);
  const DesignOptions o = Options();
  if (pr.kind == Kind::kBrlMinGamma) {
    const double ref = testing::RiccatiOptimalGamma(p);
    const DesignResult r = DesignMinGamma(p, "brl", 0.0, o);
    EXPECT_EQ(r.summary.backend, backend);
    double limit = 1.01;
    bool may_fail = false;
    const auto it = KnownLimits().find({backend, pr.plant});
    if (it != KnownLimits().end()) {
      limit = it->second;
      may_fail = limit == 0.0;
    }
    if (!may_fail) ASSERT_TRUE(r.certified) << r.summary.message;
    if (r.certified) {
      // No false certificate: the certified γ is achievable by the independent Riccati test.
      EXPECT_TRUE(testing::RiccatiGammaFeasible(p, r.gamma * (1 + 1e-9)));
      EXPECT_GE(r.gamma, ref * (1 - 1e-6));
      if (!may_fail) EXPECT_LT(r.gamma, ref * limit) << "riccati " << ref;
      EXPECT_TRUE(CheckBrl(p, r.K, r.gamma, r.certificate, CertificateOptions()).certified);
    }
    // The min-γ solve never reaches below the optimum (its margin is the blocks', not a solver's).
    if (std::isfinite(r.summary.solver_min_gamma)) EXPECT_GE(r.summary.solver_min_gamma, ref * (1 - 1e-6));
    if (backend == Backend::kBarrier) {
      // The barrier reaches γ* itself within 1 % on every plant, plant 13 included.
      EXPECT_LT(r.summary.solver_min_gamma, ref * 1.01);
    }
    // Below the optimum nothing may be certified.
    const DesignResult below = Design(p, "brl", 0.97 * ref, 0.0, o);
    EXPECT_FALSE(below.certified);
    EXPECT_LE(below.margin.raw, 0.0);
    return;
  }
  DesignResult r;
  if (pr.kind == Kind::kTheorem1) {
    DesignOptions ot = o;
    // The quarter car starts from the published gain, as `tausynth design` does: without it the
    // NLP diverges from the BRL and random starts (measured: DIVERGING_ITERATES).
    if (pr.plant < 0) ot.seed_gains.push_back(testing::ControllerI());
    r = Design(p, "theorem1", pr.gamma, pr.tau_bar_s, ot);
  } else {
    r = Certify(p, "fixed_gain", testing::ControllerI(), pr.gamma, pr.tau_bar_s, o);
  }
  // The factory's choice: the chosen backend does the work; with the barrier a bilinear condition
  // (Theorem 1 with K free) runs as the alternation of its convex halves.
  EXPECT_EQ(r.summary.backend, backend);
  EXPECT_EQ(r.summary.solver, backend == Backend::kIpopt                                 ? "ipopt"
                              : pr.kind == Kind::kTheorem1 ? "alternation"
                                                           : "barrier");
  // The paper's point certifies, except the fixed-gain LMI through the NLP, a known limit: Ipopt
  // stops at an acceptable point where (7) and (27) fail the certificate (measured), while the
  // barrier finds the LMI's optimum.
  const bool known_limit = backend == Backend::kIpopt && pr.kind == Kind::kFixedGain;
  if (pr.plant < 0 && !known_limit) ASSERT_TRUE(r.certified) << r.summary.message;
  if (!r.certified) {
    EXPECT_FALSE(r.certificate_message.empty());
    return;
  }
  // Re-checked from the returned matrices, and the delay-free loop independently: stable with
  // ‖T‖∞ < γ (Theorem 1 covers τ = 0), so γ is at least the delay-free optimum.
  EXPECT_TRUE(CheckTheorem1(p, r.K, r.gamma, r.tau_bar_s, r.certificate, CertificateOptions()).certified);
  const Eigen::MatrixXd Acl = p.A + p.B2 * r.K, Ccl = p.C1 + p.D12 * r.K;
  EXPECT_TRUE(HinfBelow(Acl, p.B1, Ccl, r.gamma));
  if (pr.plant >= 0) EXPECT_GE(r.gamma, testing::RiccatiOptimalGamma(p) * (1 - 1e-6));
  EXPECT_GT(r.margin.raw, 0.0);
}

std::vector<Case> AllCases() {
  std::vector<Problem> problems;
  for (int k = 0; k < 20; ++k) problems.push_back({"brl_min_gamma_plant" + std::to_string(k), Kind::kBrlMinGamma, k});
  problems.push_back({"theorem1_quarter_car_gamma11_tau26ms", Kind::kTheorem1, -1, 11.0, 0.026});
  problems.push_back({"fixed_gain_controller_I_gamma11_tau26ms", Kind::kFixedGain, -1, 11.0, 0.026});
  // Theorem 1 at 2 γ* and a small τ̄ on some of the random plants (certified or not; checked
  // when certified).
  for (int k : {0, 3, 5, 8}) {
    const double g = 2.0 * testing::RiccatiOptimalGamma(CataloguePlants()[k]);
    problems.push_back({"theorem1_plant" + std::to_string(k) + "_2gammastar_tau1ms", Kind::kTheorem1, k, g, 1e-3});
  }
  std::vector<Case> cases;
  for (Backend b : {Backend::kBarrier, Backend::kIpopt})
    for (const auto& pr : problems) cases.push_back({b, pr});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, Catalogue, ::testing::ValuesIn(AllCases()), CaseName);

}  // namespace
}  // namespace tausynth::synth
