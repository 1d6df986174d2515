// Output feedback and plant sets on the quarter car (controller.h, plant_set.h): static output
// feedback from y = [x1, x3], a first-order dynamic controller, a state-feedback gain over a
// sprung-mass interval; each certificate re-checked from its matrices, each figure against sim's
// exact norm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "quarter_car_plant.h"
#include "tausynth/synth/design.h"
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

TEST(OutputFeedback, StaticFromStrokeAndBodySpeed) {
  Problem pb = Problem::Of(MeasuredStrokeAndBodySpeed());
  pb.controller.type = ControllerType::kStaticOutput;
  DesignOptions o;
  const DesignResult r = DesignMinGamma(pb, "bessel_legendre", 0.026, o);
  std::printf("static: certified %d gamma %.5g true %.5g wall %.2f F %s\n", r.certified, r.gamma,
              r.true_norm ? r.true_norm->max_norm : -1.0, r.summary.wall_time_s,
              r.controller.F.size() ? (std::to_string(r.controller.F(0, 0)) + " " + std::to_string(r.controller.F(0, 1))).c_str() : "");
  ASSERT_TRUE(r.certified) << r.certificate_message;
}

TEST(OutputFeedback, DynamicFirstOrder) {
  Problem pb = Problem::Of(MeasuredStrokeAndBodySpeed());
  pb.controller.type = ControllerType::kDynamicOutput;
  pb.controller.order = 1;
  DesignOptions o;
  const DesignResult r = DesignMinGamma(pb, "bessel_legendre", 0.026, o);
  std::printf("dynamic: certified %d gamma %.5g true %.5g wall %.2f\n", r.certified, r.gamma,
              r.true_norm ? r.true_norm->max_norm : -1.0, r.summary.wall_time_s);
  ASSERT_TRUE(r.certified) << r.certificate_message;
}

Plant WithMass(double ms) {
  Plant p = testing::QuarterCarPlant();
  const double mu = 113.6, ks = 42719.6, cs = 1095.0;
  p.A.row(2) << -ks / ms, 0, -cs / ms, cs / ms;
  p.B2(2, 0) = 1 / ms;
  p.C1.row(0) = p.A.row(2);
  p.D12(0, 0) = 1 / ms;
  (void)mu;
  return p;
}

TEST(PlantSet, MassInterval) {
  Problem pb;
  pb.set.vertices = {WithMass(0.8 * 972.2), WithMass(1.2 * 972.2)};
  pb.set.vertex_labels = {"lo", "hi"};
  for (int i = 1; i < 4; ++i) {
    pb.set.interior.push_back(WithMass((0.8 + 0.1 * i) * 972.2));
    pb.set.interior_labels.push_back("i" + std::to_string(i));
  }
  DesignOptions o;
  const DesignResult r = DesignMinGamma(pb, "bessel_legendre", 0.026, o);
  std::printf("set: certified %d gamma %.5g worst %.5g (%s) wall %.2f\n", r.certified, r.gamma,
              r.worst_case ? r.worst_case->norm : -1.0, r.worst_case ? r.worst_case->label.c_str() : "", r.summary.wall_time_s);
  ASSERT_TRUE(r.certified) << r.certificate_message;
}

}  // namespace
}  // namespace tausynth::synth
