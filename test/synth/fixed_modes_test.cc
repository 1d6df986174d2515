// The PBH test of plant.h (UnstabilisableModes, FixedModes) on random plants with a known
// uncontrollable (or unseen) mode built in by a similarity transform, and on controllable plants;
// and Diagnose (design.h) stopping every entry point before a solve.
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gaussian_plant.h"
#include "plant_families.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant.h"
#include "tausynth/synth/search.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

MatrixXd Rnd(int r, int c, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = N(*rng);
  return M;
}

// A well-conditioned random similarity: an orthogonal factor times a diagonal in [0.5, 2].
MatrixXd Similarity(int n, std::mt19937_64* rng) {
  const Eigen::HouseholderQR<MatrixXd> qr(Rnd(n, n, rng));
  const MatrixXd Q = qr.householderQ();
  std::uniform_real_distribution<double> U(0.5, 2.0);
  MatrixXd D = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) D(i, i) = U(*rng);
  return Q * D;
}

// A plant in Kalman form: x = [x_c; x_u] with x_u (k states, dynamics A22) out of reach of u,
// then T (·) T⁻¹. excite / see: whether w reaches x_u and z sees it (the mode's right eigenvector
// has an x_c part through A12, so a hidden mode that z must not see has A12 = 0 too).
Plant Hidden(const MatrixXd& A22, int n, int m, bool excite, bool see, std::mt19937_64* rng) {
  const int k = static_cast<int>(A22.rows()), c = n - k;
  MatrixXd A = MatrixXd::Zero(n, n), B2 = MatrixXd::Zero(n, m), B1 = MatrixXd::Zero(n, 1);
  A.topLeftCorner(c, c) = Rnd(c, c, rng) / 2.0 - 2.0 * MatrixXd::Identity(c, c);
  if (see) A.topRightCorner(c, k) = Rnd(c, k, rng);
  A.bottomRightCorner(k, k) = A22;
  B2.topRows(c) = Rnd(c, m, rng);
  B1.topRows(c) = Rnd(c, 1, rng);
  if (excite) B1.bottomRows(k) = Rnd(k, 1, rng);
  MatrixXd C1 = MatrixXd::Zero(2 + m, n);
  C1.topLeftCorner(2, c) = Rnd(2, c, rng);
  if (see) C1.topRightCorner(2, k) = Rnd(2, k, rng);
  const MatrixXd T = Similarity(n, rng), Ti = T.inverse();
  Plant p;
  p.A = T * A * Ti;
  p.B1 = T * B1;
  p.B2 = T * B2;
  p.C1 = C1 * Ti;
  p.D12 = MatrixXd::Zero(2 + m, m);
  p.D12.bottomRows(m) = MatrixXd::Identity(m, m);
  return p;
}

MatrixXd Rotation(double a, double b) { return (MatrixXd(2, 2) << a, b, -b, a).finished(); }

struct Family {
  const char* name;
  MatrixXd A22;
  std::complex<double> lambda;  // the mode to find (Im ≥ 0)
  bool excite, see;
  bool expect_infinite_norm;
};

std::vector<Family> Families() {
  return {
      {"real unstable", MatrixXd::Constant(1, 1, 0.5), {0.5, 0.0}, true, true, false},
      {"integrator", MatrixXd::Constant(1, 1, 0.0), {0.0, 0.0}, true, true, true},
      {"complex unstable pair", Rotation(0.3, 2.0), {0.3, 2.0}, true, true, false},
      {"imaginary-axis pair, excited and seen", Rotation(0.0, 3.0), {0.0, 3.0}, true, true, true},
      {"imaginary-axis pair, not excited", Rotation(0.0, 3.0), {0.0, 3.0}, false, true, false},
      {"imaginary-axis pair, not seen", Rotation(0.0, 3.0), {0.0, 3.0}, true, false, false},
  };
}

TEST(FixedModes, FindsTheHiddenModeOfEveryFamily) {
  std::mt19937_64 rng(7);
  for (const Family& f : Families()) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 3 + trial % 5, m = 1 + trial % 2;
      const Plant p = Hidden(f.A22, n, m, f.excite, f.see, &rng);
      const std::vector<FixedMode> modes = UnstabilisableModes(p);
      ASSERT_EQ(modes.size(), 1u) << f.name << " trial " << trial;
      const FixedMode& mode = modes[0];
      EXPECT_LT(std::abs(mode.eigenvalue - f.lambda), 1e-8) << f.name << " " << mode.eigenvalue;
      EXPECT_LT(mode.controllability, 1e-12) << f.name;
      EXPECT_TRUE(mode.unstable);
      EXPECT_FALSE(mode.unseen);
      EXPECT_EQ(mode.infinite_norm, f.expect_infinite_norm) << f.name << " trial " << trial;
      const std::string text = DescribeUnstabilisable(modes);
      EXPECT_NE(text.find("uncontrollable from u"), std::string::npos) << text;
      EXPECT_EQ(text.find("infinite") != std::string::npos, f.expect_infinite_norm) << text;
    }
  }
}

TEST(FixedModes, AStableHiddenModeIsNoDiagnosis) {
  // Out of reach of u but decaying: a gain stabilises the rest, so nothing is reported.
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Plant p = Hidden(trial % 2 ? Rotation(-0.2, 1.0) : MatrixXd::Constant(1, 1, -1.0), 4 + trial % 3, 1, true,
                           true, &rng);
    EXPECT_TRUE(UnstabilisableModes(p).empty()) << trial;
  }
}

TEST(FixedModes, ControllablePlantsAreNeverDiagnosed) {
  // Gaussian plants (unstable modes included: A = N(0,1)/4 has some) are controllable almost
  // surely, by a wide margin against the test's tolerance.
  int unstable_plants = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const int n = 2 + static_cast<int>(seed % 7), m = 1 + static_cast<int>(seed % 3);
    const Plant p = testing::GaussianPlant(n, m, seed);
    unstable_plants += p.A.eigenvalues().real().maxCoeff() > 0.0;
    EXPECT_TRUE(UnstabilisableModes(p).empty()) << "seed " << seed << ": " << DescribeUnstabilisable(UnstabilisableModes(p));
    std::mt19937_64 rng(seed);
    EXPECT_TRUE(FixedModes(p, Rnd(m, n, &rng)).empty()) << "seed " << seed;
  }
  EXPECT_GT(unstable_plants, 50);  // the test is not only about stable plants
}

TEST(FixedModes, TheCampaignFamiliesAreNeverDiagnosed) {
  // Every family of the random-plant campaign is stabilisable (the BRL certifies each one);
  // the badly scaled family (states scaled by 10^±3) once gave a false diagnosis when the PBH
  // test's relative tolerance was taken in the plant's own coordinates.
  int checked = 0;
  for (testing::Family f : testing::AllFamilies())
    for (int i = 0; i < 12; ++i) {
      const testing::FamilyPlant fp = testing::DrawPlant(f, i);
      EXPECT_EQ(DescribeUnstabilisable(UnstabilisableModes(fp.plant)), "") << fp.name();
      ++checked;
    }
  EXPECT_EQ(checked, 84);
}

TEST(FixedModes, AGivenGainThatDoesNotSeeAnUnstableModeKeepsIt) {
  // A controllable plant with an unstable real mode λ = 0.7 whose eigenvector v = T e1 the gain
  // K = K̄ T⁻¹ (K̄ e1 = 0) does not see: λ stays a root of det(sI − A − B2 K e^{−sτ}) for every τ.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 4, m = 1 + trial % 2;
    MatrixXd A = Rnd(n, n, &rng) / 2.0 - 2.0 * MatrixXd::Identity(n, n);
    A.col(0).setZero();
    A(0, 0) = 0.7;
    const MatrixXd T = Similarity(n, &rng), Ti = T.inverse();
    Plant p;
    p.A = T * A * Ti;
    p.B2 = Rnd(n, m, &rng);
    p.B1 = Rnd(n, 1, &rng);
    p.C1 = Rnd(2, n, &rng);
    p.D12 = MatrixXd::Zero(2, m);
    ASSERT_TRUE(UnstabilisableModes(p).empty()) << trial;
    MatrixXd Kbar = Rnd(m, n, &rng);
    Kbar.col(0).setZero();
    const std::vector<FixedMode> modes = FixedModes(p, Kbar * Ti);
    ASSERT_EQ(modes.size(), 1u) << trial;
    EXPECT_NEAR(modes[0].eigenvalue.real(), 0.7, 1e-9);
    EXPECT_EQ(modes[0].eigenvalue.imag(), 0.0);
    EXPECT_TRUE(modes[0].unseen);
    EXPECT_NE(DescribeUnstabilisable(modes, "the given gain K").find("unseen by the given gain K"), std::string::npos);
    // A gain that sees the mode: nothing.
    EXPECT_TRUE(FixedModes(p, Rnd(m, n, &rng)).empty()) << trial;
  }
}

// data/examples/unstabilisable.toml: the mode at +1 is out of reach of B2.
Plant Unstabilisable() {
  Plant p;
  p.A = (MatrixXd(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  p.B1 = (MatrixXd(2, 1) << 1.0, 1.0).finished();
  p.B2 = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  p.C1 = (MatrixXd(3, 2) << 1.0, 0.0, 0.0, 1.0, 0.0, 0.0).finished();
  p.D12 = (MatrixXd(3, 1) << 0.0, 0.0, 1.0).finished();
  return p;
}

void ExpectDiagnosed(const DesignResult& r, const std::string& what) {
  EXPECT_FALSE(r.certified) << what;
  EXPECT_NE(r.diagnosis.find("mode lambda = 1 (Re >= 0) is uncontrollable from u"), std::string::npos)
      << what << ": " << r.diagnosis;
  EXPECT_EQ(r.certificate_message, r.diagnosis) << what;
  EXPECT_EQ(r.summary.termination, SolveTermination::kNotRun) << what;
  EXPECT_EQ(r.summary.solves, 0) << what;
  EXPECT_EQ(r.summary.newton_steps, 0) << what;
  EXPECT_TRUE(r.checks.empty()) << what;
}

TEST(Diagnose, EveryEntryPointStopsBeforeASolve) {
  const Plant p = Unstabilisable();
  int solve_events = 0;
  DesignOptions o;
  o.progress = [&](const ProgressEvent& e) { solve_events += e.kind == "solve"; };
  ExpectDiagnosed(Design(p, "brl", 10.0, 0.0, o), "brl");
  ExpectDiagnosed(Design(p, "theorem1", 10.0, 0.02, o), "theorem1");
  ExpectDiagnosed(Design(p, "bessel_legendre", 10.0, 0.02, o), "bessel_legendre");
  ExpectDiagnosed(DesignMinGamma(p, "brl", 0.0, o), "brl min gamma");
  ExpectDiagnosed(DesignMinGamma(p, "theorem1", 0.02, o), "theorem1 min gamma");
  ExpectDiagnosed(DesignMinGamma(p, "bessel_legendre", 0.02, o), "bessel_legendre min gamma");
  const MatrixXd K = (MatrixXd(1, 2) << 0.0, -1.0).finished();
  for (const char* m : {"fixed_gain", "bessel_legendre"}) {
    const DesignResult c = Certify(p, m, K, 10.0, 0.02, o);
    ExpectDiagnosed(c, std::string("certify ") + m);
    EXPECT_EQ(c.K, K);  // the given gain stays in the result
    ExpectDiagnosed(CertifyMinGamma(p, m, K, 0.02, o), std::string("certify min gamma ") + m);
  }
  SearchOptions so;
  so.design = o;
  for (const char* m : {"theorem1", "bessel_legendre"}) {
    so.method = m;
    const SearchSummary a = SearchMaxTauBar(p, 10.0, so), b = SearchMinGamma(p, 0.02, so);
    for (const SearchSummary* s : {&a, &b}) {
      EXPECT_EQ(s->termination, BracketTermination::kNoCertifiedPoint) << m;
      EXPECT_FALSE(s->has_certified);
      EXPECT_EQ(s->solves, 0);
      EXPECT_TRUE(s->probes.empty());
      ASSERT_TRUE(s->design.has_value());
      ExpectDiagnosed(*s->design, std::string("search ") + m);
    }
    const FrontierSummary f = Frontier(p, {0.0, 0.01, 0.02}, so);
    ASSERT_EQ(f.points.size(), 3u);
    EXPECT_EQ(f.certified_points, 0);
    EXPECT_EQ(f.solves, 0);
    for (const FrontierPoint& pt : f.points) ExpectDiagnosed(pt.design, std::string("frontier ") + m);
  }
  EXPECT_EQ(solve_events, 0);
}

TEST(Diagnose, OutputFeedbackAndGivenGainsAskWhatTheFeedbackSees) {
  // Controllable from u, but the measured output y = x2 does not see the unstable mode (x2 feeds
  // x1, x1 never reaches x2; its eigenvector is e1): no output feedback stabilises the loop, while
  // state feedback can.
  Plant p;
  p.A = (MatrixXd(2, 2) << 0.5, 1.0, 0.0, -1.0).finished();
  p.B1 = (MatrixXd(2, 1) << 1.0, 0.0).finished();
  p.B2 = (MatrixXd(2, 1) << 1.0, 1.0).finished();
  p.C1 = (MatrixXd(1, 2) << 1.0, 1.0).finished();
  p.D12 = MatrixXd::Zero(1, 1);
  p.C2 = (MatrixXd(1, 2) << 0.0, 1.0).finished();
  Problem sf = Problem::Of(p);
  EXPECT_EQ(Diagnose(sf), "");
  Problem of = sf;
  of.controller.type = ControllerType::kStaticOutput;
  const std::string d = Diagnose(of);
  EXPECT_NE(d.find("mode lambda = 0.5 (Re >= 0) is unseen by the measured output y = C2 x"), std::string::npos) << d;
  // A given state gain blind to the mode (K e1 = 0) keeps it; one that sees it does not.
  const MatrixXd blind = (MatrixXd(1, 2) << 0.0, -3.0).finished();
  const Controller kb = Controller::State(blind);
  EXPECT_NE(Diagnose(sf, &kb).find("unseen by the given gain K"), std::string::npos);
  const Controller ks = Controller::State((MatrixXd(1, 2) << -3.0, 0.0).finished());
  EXPECT_EQ(Diagnose(sf, &ks), "");
  const DesignResult c = Certify(p, "fixed_gain", blind, 10.0, 0.01, DesignOptions());
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.summary.solves, 0);
  EXPECT_NE(c.diagnosis.find("unseen by the given gain K"), std::string::npos) << c.diagnosis;
}

}  // namespace
}  // namespace tausynth::synth
