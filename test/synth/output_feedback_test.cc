// Output feedback on the quarter car (controller.h): static output feedback u = F y(t − τ) from
// y = [x1, x3] (suspension stroke and body speed) and a first-order dynamic controller from the
// same y, each at min γ for τ̄ = 26 ms; each certificate re-checked from its matrices, each
// figure against sim's exact norm. The dense search over F that the static design is compared
// with is test/bench/output_feedback_bench.cc.
#include <gtest/gtest.h>

#include <cmath>

#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stored_design.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

Plant MeasuredStrokeAndBodySpeed() {
  Plant p = testing::QuarterCarPlant();
  p.C2 = MatrixXd::Zero(2, 4);
  p.C2(0, 0) = 1.0;  // x1, suspension stroke
  p.C2(1, 2) = 1.0;  // x3, body speed
  return p;
}

// The certificate of a result rebuilt from its stored matrices alone (stored_design.h).
bool Recheck(const Plant& p, const DesignResult& r) {
  StoredDesign d;
  d.method = r.method;
  d.plant = p;
  d.K = r.K;
  d.gamma = r.gamma;
  d.tau_bar_s = r.tau_bar_s;
  d.matrices = r.certificate;
  d.order = r.order;
  d.breakpoints_s = r.breakpoints_s;
  d.controller = r.controller;
  return CheckStoredDesign(d, CertificateOptions()).certified;
}

// Static output feedback at min γ, 26 ms: certified within 2 % of its own true worst-case norm
// (measured: γ 5.675 against 5.619, F = [-56801, -26153]), K = F C2 with the unmeasured columns
// exactly zero.
TEST(OutputFeedback, StaticFromStrokeAndBodySpeedCertifiedWithin2Percent) {
  const Plant p = MeasuredStrokeAndBodySpeed();
  Problem pb = Problem::Of(p);
  pb.controller.type = ControllerType::kStaticOutput;
  const DesignResult r = DesignMinGamma(pb, "bessel_legendre", 0.026, DesignOptions());
  ASSERT_TRUE(r.certified) << r.certificate_message;
  ASSERT_EQ(r.controller.type, ControllerType::kStaticOutput);
  ASSERT_EQ(r.controller.F.rows(), 1);
  ASSERT_EQ(r.controller.F.cols(), 2);
  EXPECT_EQ(r.K(0, 1), 0.0);
  EXPECT_EQ(r.K(0, 3), 0.0);
  EXPECT_DOUBLE_EQ(r.K(0, 0), r.controller.F(0, 0));
  EXPECT_DOUBLE_EQ(r.K(0, 2), r.controller.F(0, 1));
  const TrueNormFigures t = EvaluateTrueNorm(p, r.K, r.gamma, 0.026, 21);
  EXPECT_GE(r.gamma, t.max_norm);
  EXPECT_LE(r.gamma, 1.02 * t.max_norm);
  EXPECT_GT(t.delay_margin_s, 0.026);
  EXPECT_TRUE(Recheck(p, r));
}

// A structure mask holds its zeros exactly: F = [f1, 0] (stroke only).
TEST(OutputFeedback, StructureMaskHoldsZerosExactly) {
  const Plant p = MeasuredStrokeAndBodySpeed();
  Problem pb = Problem::Of(p);
  pb.controller.type = ControllerType::kStaticOutput;
  pb.controller.mask = MatrixXd::Zero(1, 2);
  pb.controller.mask(0, 1) = 1.0;  // body speed only
  DesignOptions o;
  o.random_starts = 0;
  const DesignResult r = Design(pb, "bessel_legendre", 12.0, 0.026, o);
  ASSERT_EQ(r.controller.F.cols(), 2);
  EXPECT_EQ(r.controller.F(0, 0), 0.0);
  EXPECT_NE(r.controller.F(0, 1), 0.0);
  if (r.certified) EXPECT_TRUE(Recheck(p, r));
  EXPECT_TRUE(r.certified) << r.certificate_message;
}

// First-order dynamic output feedback from the same y at min γ, 26 ms: certified, and its true
// worst-case norm no worse than the static controller's (measured: γ 6.069, true 5.619).
TEST(OutputFeedback, FirstOrderDynamicNoWorseThanStatic) {
  const Plant p = MeasuredStrokeAndBodySpeed();
  Problem st = Problem::Of(p);
  st.controller.type = ControllerType::kStaticOutput;
  DesignOptions o;
  o.random_starts = 0;
  o.true_norm.theorem1_start = false;
  const DesignResult s = DesignMinGamma(st, "bessel_legendre", 0.026, o);
  ASSERT_TRUE(s.certified);
  Problem dy = Problem::Of(p);
  dy.controller.type = ControllerType::kDynamicOutput;
  dy.controller.order = 1;
  const DesignResult r = DesignMinGamma(dy, "bessel_legendre", 0.026, o);
  ASSERT_TRUE(r.certified) << r.certificate_message;
  ASSERT_EQ(r.controller.order(), 1);
  const WorstCase ws = EvaluateWorstCase(st.set, s.controller, 0.026);
  const WorstCase wd = EvaluateWorstCase(dy.set, r.controller, 0.026);
  EXPECT_LE(wd.norm, ws.norm * (1.0 + 1e-3));
  EXPECT_GE(r.gamma, wd.norm);
  EXPECT_TRUE(Recheck(p, r));
}

}  // namespace
}  // namespace tausynth::synth
