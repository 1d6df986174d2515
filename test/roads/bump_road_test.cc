// Tests of the bump of Eq. (30).

#include "tausynth/roads/bump_road.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tausynth::roads {
namespace {

TEST(BumpRoad, ShapeOfEq30) {
  const BumpRoad b(BumpRoadParams{});  // a = 0.1 m, l = 2 m, v0 = 12.5 m/s
  EXPECT_DOUBLE_EQ(b.duration_s(), 0.16);
  EXPECT_EQ(b.zr_m(-0.01), 0.0);
  EXPECT_EQ(b.zr_m(0.0), 0.0);
  EXPECT_NEAR(b.zr_m(0.08), 0.1, 1e-15);  // the top, at l / (2 v0)
  EXPECT_NEAR(b.zr_m(0.16), 0.0, 1e-15);
  EXPECT_EQ(b.zr_m(0.2), 0.0);
  EXPECT_EQ(b.w_m_per_s(0.2), 0.0);
  EXPECT_EQ(b.w_m_per_s(-1.0), 0.0);
  // w = ż_r inside the bump.
  for (double t : {0.01, 0.05, 0.079, 0.12, 0.155}) {
    const double h = 1e-7;
    EXPECT_NEAR((b.zr_m(t + h) - b.zr_m(t - h)) / (2 * h), b.w_m_per_s(t), 1e-6) << t;
  }
  // Peak velocity (a/2)(2π v0 / l) at the quarter points.
  EXPECT_NEAR(b.w_m_per_s(0.04), 0.05 * 2 * M_PI * 12.5 / 2.0, 1e-12);
}

TEST(BumpRoad, InvalidParamsThrow) {
  BumpRoadParams p;
  p.length_m = 0.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("length_m"), std::string::npos);
  EXPECT_THROW(BumpRoad{p}, std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::roads
