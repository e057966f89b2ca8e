// The per-grain stability checks of core/physics/stability.h, one detector at a time.
#include <gtest/gtest.h>

#include <limits>

#include "core/physics/stability.h"

namespace sg {
namespace {

using V = Vec3<double>;
const V kLo{-1, -1, -1}, kHi{1, 1, 1}, kZero{0, 0, 0};

TEST(StabilityChecks, HealthyGrainPasses) {
  EXPECT_TRUE(check_grain_alone(V{0.5, 0, 0}, V{1, 0, 0}, V{10, 0, 0}, kLo, kHi, 2.0).ok());
}

TEST(StabilityChecks, NaNOrInfInAnyStateIsNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    for (int k = 0; k < 3; ++k) {
      V x{0, 0, 0}, v{0, 0, 0}, w{0, 0, 0};
      x[k] = bad;
      EXPECT_EQ(check_grain_alone(x, v, w, kLo, kHi, 2.0).issue, HealthIssue::NonFinite);
      x[k] = 0, v[k] = bad;
      EXPECT_EQ(check_grain_alone(x, v, w, kLo, kHi, 2.0).issue, HealthIssue::NonFinite);
      v[k] = 0, w[k] = bad;
      EXPECT_EQ(check_grain_alone(x, v, w, kLo, kHi, 2.0).issue, HealthIssue::NonFinite);
    }
  }
}

TEST(StabilityChecks, OutsideTheBoxReportsTheDistance) {
  const auto r = check_grain_alone(V{0, 1.25, 0}, kZero, kZero, kLo, kHi, 2.0);
  EXPECT_EQ(r.issue, HealthIssue::OutsideDomain);
  EXPECT_DOUBLE_EQ(r.value, 0.25);
  EXPECT_EQ(check_grain_alone(V{0, 0, -1.5}, kZero, kZero, kLo, kHi, 2.0).issue, HealthIssue::OutsideDomain);
}

TEST(StabilityChecks, TooFastReportsSpeedAndLimit) {
  const auto r = check_grain_alone(V{0, 0, 0}, V{3, 4, 0}, kZero, kLo, kHi, 2.0);
  EXPECT_EQ(r.issue, HealthIssue::TooFast);
  EXPECT_DOUBLE_EQ(r.value, 5.0);
  EXPECT_DOUBLE_EQ(r.limit, 2.0);
}

Wall<double> floor_plane() {
  Wall<double> w;
  w.kind = WallKind::Plane;
  return w;  // z = 0, normal +z
}

TEST(StabilityChecks, PlaneWallOverlapAndCrossing) {
  const Wall<double> w = floor_plane();
  EXPECT_TRUE(check_grain_wall(w, 0, V{0, 0, 0.95}, 1.0, 0.1).ok());  // 5 % overlap
  const auto over = check_grain_wall(w, 3, V{0, 0, 0.8}, 1.0, 0.1);
  EXPECT_EQ(over.issue, HealthIssue::WallOverlap);
  EXPECT_NEAR(over.value, 0.2, 1e-12);
  EXPECT_EQ(over.other, 3);
  const auto inside = check_grain_wall(w, 0, V{0, 0, -0.3}, 1.0, 0.1);
  EXPECT_EQ(inside.issue, HealthIssue::InsideWall);
  EXPECT_NEAR(inside.value, 0.3, 1e-12);
}

TEST(StabilityChecks, RectangleOverlapFromEitherSide) {
  Wall<double> w;
  w.kind = WallKind::Rectangle;
  w.half_u = w.half_v = 1.0;
  EXPECT_TRUE(check_grain_wall(w, 0, V{0, 0, 0.2}, 0.1, 0.25).ok());
  EXPECT_EQ(check_grain_wall(w, 0, V{0, 0, -0.07}, 0.1, 0.25).issue, HealthIssue::WallOverlap);
  EXPECT_EQ(check_grain_wall(w, 0, V{0, 0, 0.07}, 0.1, 0.25).issue, HealthIssue::WallOverlap);
}

TEST(StabilityChecks, PairOverlapIsAFractionOfTheSmallerRadius) {
  // r = 1 and 0.5 at distance 1.4: overlap 0.1 = 20 % of the smaller radius.
  EXPECT_TRUE(check_grain_pair(V{0, 0, 0}, 1.0, V{1.4, 0, 0}, 0.5, 7, 0.25).ok());
  const auto r = check_grain_pair(V{0, 0, 0}, 1.0, V{1.4, 0, 0}, 0.5, 7, 0.15);
  EXPECT_EQ(r.issue, HealthIssue::GrainOverlap);
  EXPECT_NEAR(r.value, 0.2, 1e-12);
  EXPECT_EQ(r.other, 7);
  EXPECT_TRUE(check_grain_pair(V{0, 0, 0}, 1.0, V{2, 0, 0}, 1.0, 7, 0.01).ok());  // touching, no overlap
}

}  // namespace
}  // namespace sg
