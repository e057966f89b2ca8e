// Grain–wall geometry (core/physics/wall.h): planes, rectangles, their edges and the outlet slot.
#include <gtest/gtest.h>

#include "core/physics/wall.h"

namespace sg {
namespace {

Wall<double> bottom_with_slot(bool open) {
  Wall<double> w;
  w.kind = WallKind::Rectangle;
  w.origin = {0, 0, 0};
  w.normal = {0, 0, 1};
  w.half_u = 0.1;
  w.half_v = 0.01;
  w.slot_half_width = 0.02;
  w.slot_open = open;
  return w;
}

bool touch(const Wall<double>& w, Vec3<double> x, double r, ContactPoint<double>& c) {
  return grain_wall_contact<double>(w, x, {0, 0, 0}, {0, 0, 0}, r, 1.0, c);
}

TEST(Wall, PlaneIsOneSidedAndPushesBackAGrainThatCrossedIt) {
  Wall<double> plane;
  plane.origin = {0, 0, 0};
  plane.normal = {0, 0, 1};
  ContactPoint<double> c;
  EXPECT_FALSE(touch(plane, {0, 0, 0.011}, 0.01, c));
  ASSERT_TRUE(touch(plane, {0, 0, 0.009}, 0.01, c));
  EXPECT_NEAR(c.overlap, 0.001, 1e-15);
  EXPECT_EQ(c.normal.z, 1.0);
  ASSERT_TRUE(touch(plane, {0, 0, -0.002}, 0.01, c));  // centre behind the plane
  EXPECT_NEAR(c.overlap, 0.012, 1e-15);
  EXPECT_EQ(c.normal.z, 1.0);
}

TEST(Wall, ClosedSlotIsSolidPlate) {
  ContactPoint<double> c;
  ASSERT_TRUE(touch(bottom_with_slot(false), {0, 0, 0.009}, 0.01, c));
  EXPECT_NEAR(c.overlap, 0.001, 1e-15);
}

TEST(Wall, OpenSlotLetsGrainsThroughAndItsEdgesPush) {
  ContactPoint<double> c;
  const auto w = bottom_with_slot(true);
  EXPECT_FALSE(touch(w, {0, 0, 0.009}, 0.01, c));      // above the middle of the hole
  EXPECT_FALSE(touch(w, {0, 0, -0.05}, 0.01, c));      // fallen through
  // Grain over the slot edge at x = 0.02, centre 6 mm inside the hole and 6 mm above: touches the edge.
  ASSERT_TRUE(touch(w, {0.014, 0, 0.006}, 0.01, c));
  EXPECT_NEAR(c.overlap, 0.01 - std::sqrt(2 * 0.006 * 0.006), 1e-15);
  EXPECT_NEAR(c.normal.x, -std::sqrt(0.5), 1e-12);  // pushed away from the edge, into the hole
  EXPECT_NEAR(c.normal.z, std::sqrt(0.5), 1e-12);
  // Beyond the edge on the solid side the plate acts normally.
  ASSERT_TRUE(touch(w, {0.05, 0, 0.008}, 0.01, c));
  EXPECT_NEAR(c.overlap, 0.002, 1e-15);
}

TEST(Wall, RectangleIsFiniteAndTwoSided) {
  ContactPoint<double> c;
  const auto w = bottom_with_slot(false);
  EXPECT_FALSE(touch(w, {0.2, 0, 0.0}, 0.01, c));  // beyond its end
  ASSERT_TRUE(touch(w, {0, 0, -0.008}, 0.01, c));  // from below
  EXPECT_NEAR(c.normal.z, -1.0, 1e-15);
  ASSERT_TRUE(touch(w, {0.105, 0, 0.0}, 0.01, c));  // at its end edge
  EXPECT_NEAR(c.normal.x, 1.0, 1e-15);
  EXPECT_NEAR(c.overlap, 0.005, 1e-15);
}

TEST(Wall, SurfaceVelocityIncludesSpin) {
  Wall<double> plane;
  ContactPoint<double> c;
  // Spin +y at 10 rad/s, r = 0.01: the lowest point moves at −0.1 m/s along x.
  ASSERT_TRUE(grain_wall_contact<double>(plane, {0, 0, 0.009}, {0, 0, 0}, {0, 10, 0}, 0.01, 1.0, c));
  EXPECT_NEAR(c.relative_velocity.x, -0.1, 1e-15);
}

TEST(Wall, CylinderHoldsGrainsInsideAndPushesInwards) {
  Wall<double> c;
  c.kind = WallKind::Cylinder;
  c.origin = {0, 0, 0};
  c.normal = {0, 0, 1};
  c.half_u = 0.1;
  ContactPoint<double> k;
  EXPECT_FALSE(touch(c, {0.05, 0, 0.3}, 0.01, k));
  ASSERT_TRUE(touch(c, {0, 0.095, -2.0}, 0.01, k));  // infinite along its axis
  EXPECT_NEAR(k.overlap, 0.005, 1e-15);
  EXPECT_NEAR(k.normal.y, -1.0, 1e-15);
  ASSERT_TRUE(touch(c, {0.08, 0.08, 0}, 0.01, k));  // centre outside: still pushed back in
  EXPECT_NEAR(k.overlap, 0.01 - (0.1 - std::sqrt(2 * 0.08 * 0.08)), 1e-15);
}

TEST(Wall, DiscHoleOpensOnlyWhenTheOutletIsOpen) {
  Wall<double> d;
  d.kind = WallKind::Disc;
  d.origin = {0, 0, 0};
  d.normal = {0, 0, 1};
  d.half_u = 0.1;
  d.slot_half_width = 0.02;
  ContactPoint<double> k;
  ASSERT_TRUE(touch(d, {0, 0, 0.008}, 0.01, k));  // closed: a whole plate
  EXPECT_NEAR(k.overlap, 0.002, 1e-15);
  d.slot_open = true;
  EXPECT_FALSE(touch(d, {0, 0, 0.008}, 0.01, k));  // open: over the hole
  ASSERT_TRUE(touch(d, {0.0, 0.016, 0.004}, 0.01, k));  // at the rim
  EXPECT_NEAR(k.overlap, 0.01 - std::sqrt(0.004 * 0.004 + 0.004 * 0.004), 1e-15);
  EXPECT_FALSE(touch(d, {0.0, 0.2, 0.004}, 0.01, k));  // beyond the edge of the disc
}

}  // namespace
}  // namespace sg
