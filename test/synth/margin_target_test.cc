// A certificate-margin target (DesignOptions::min_certificate_margin, `design --min-margin`):
// the min-γ answer is the smallest γ whose max-margin design keeps a certificate margin ≥ M,
// re-verified here from the returned matrices by the independent check.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "plant_families.h"
#include "quarter_car_plant.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/synth/design.h"

namespace tausynth::synth {
namespace {

// The certificate margin recomputed from a report's checks (required ones), as `check` does.
double ReportMargin(const CertificateReport& rep) {
  double worst = -INFINITY;
  for (const CertificateCheck& c : rep.checks)
    if (c.required) worst = std::max(worst, c.max_eig_scaled);
  return -worst;
}

// On one plant and method: M is half the certificate margin of the max-margin design at 1.5 γ₀
// (γ₀ the plain min γ), so a γ in (γ₀, 1.5 γ₀] reaches it. Returns a description for messages.
void ExpectTargetMet(const Plant& p, const std::string& method, double tau_bar, const std::string& name) {
  DesignOptions o;
  const DesignResult r0 = DesignMinGamma(p, method, tau_bar, o);
  ASSERT_TRUE(r0.certified) << name << ": " << r0.summary.FullReport();
  const DesignResult wide = Design(p, method, 1.5 * r0.gamma, tau_bar, o);
  ASSERT_TRUE(wide.certified) << name;
  const double target = 0.5 * CertificateMargin(wide);
  ASSERT_GT(target, 0.0) << name;
  ASSERT_LT(CertificateMargin(r0), target) << name << ": the min-gamma point already has the margin";

  o.min_certificate_margin = target;
  const DesignResult r = DesignMinGamma(p, method, tau_bar, o);
  ASSERT_TRUE(MeetsMarginTarget(r, target)) << name << ": " << r.summary.FullReport();
  EXPECT_GT(r.gamma, r0.gamma) << name;
  EXPECT_LE(r.gamma, 1.5 * r0.gamma * (1.0 + 1e-9)) << name;
  // Re-verified from the matrices alone.
  const CertificateReport again = method == "brl" ? CheckBrl(p, r.K, r.gamma, r.certificate, CertificateOptions())
                                                  : CheckTheorem1(p, r.K, r.gamma, tau_bar, r.certificate, CertificateOptions());
  EXPECT_TRUE(again.certified) << name << ": " << again.message;
  EXPECT_GE(ReportMargin(again), target * (1.0 - 1e-9)) << name;
  // The counts are the whole call's: the plain min γ and the probes above it.
  EXPECT_GT(r.summary.solves, r0.summary.solves) << name;
  // The probe just below (the bisection's other end, to min_gamma_tolerance) does not reach it:
  // for the BRL (convex: one max-margin optimum per γ); Theorem 1's alternation is local, and a
  // cold start below can land elsewhere, so there the answer is the search's, not a global one.
  if (method != "brl") return;
  const DesignResult below = Design(p, method, r.gamma * (1.0 - 2.0 * o.min_gamma_tolerance), tau_bar, DesignOptions());
  EXPECT_FALSE(MeetsMarginTarget(below, target))
      << name << ": gamma " << r.gamma << " is not the smallest (margin below " << CertificateMargin(below) << ")";
}

TEST(MarginTarget, BrlMinGammaOnRandomPlantsOfSeveralFamilies) {
  using testing::Family;
  int tried = 0;
  for (Family f : {Family::kStable, Family::kUnstable, Family::kLightlyDamped, Family::kBadlyScaled})
    for (int i = 0; i < 2; ++i) {
      const testing::FamilyPlant fp = testing::DrawPlant(f, i);
      ExpectTargetMet(fp.plant, "brl", 0.0, fp.name());
      ++tried;
    }
  EXPECT_EQ(tried, 8);
}

TEST(MarginTarget, Theorem1MinGammaOnTheQuarterCar) {
  ExpectTargetMet(testing::QuarterCarPlant(), "theorem1", 0.026, "quarter car, 26 ms");
}

TEST(MarginTarget, AnUnreachableTargetKeepsTheMinGammaPointAndSaysSo) {
  const Plant p = testing::QuarterCarPlant();
  DesignOptions o;
  o.min_certificate_margin = 10.0;  // the scaled margin of a negative-definite block is at most 1
  const DesignResult r = DesignMinGamma(p, "brl", 0.0, o);
  EXPECT_TRUE(r.certified);
  EXPECT_FALSE(MeetsMarginTarget(r, o.min_certificate_margin));
  EXPECT_NE(r.summary.message.find("reached the certificate margin"), std::string::npos) << r.summary.message;
}

TEST(MarginTarget, InvalidTargetsThrow) {
  DesignOptions o;
  o.min_certificate_margin = -1e-6;
  EXPECT_THROW(DesignMinGamma(testing::QuarterCarPlant(), "brl", 0.0, o), std::invalid_argument);
  o.min_certificate_margin = INFINITY;
  EXPECT_THROW(DesignMinGamma(testing::QuarterCarPlant(), "brl", 0.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::synth
