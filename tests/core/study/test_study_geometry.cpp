// The outlets of a study and their hoppers: the outlet list, the width and bed-depth rule (≥ 2.5 D0),
// the refusal of a fill that does not fit, and that an outlet's scene is what the scene file with those
// keys gives.
#include "core/study/study_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/physics/sphere.h"
#include "core/scene/hopper_builder.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

constexpr double kGeometryD = 0.004;  // grain diameter of the test hopper, m

// A number as the scene file gives it, to the last bit.
std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The 60-grain test hopper (L = 40 mm, W = 12 mm, D0 = 12 mm) with `count` grains, walls `height` m high,
// and the width and outlet given.
std::string hopper_text(int count, double height, double width = 0.04, double outlet = 0.012) {
  std::string t = test::edited(test::kNamedHopper, "count = 60", "count = " + std::to_string(count));
  t = test::edited(t, "height = 0.1", "height = " + exact(height));
  t = test::edited(t, "outlet_width = 0.012", "outlet_width = " + exact(outlet));
  return test::edited(t, "\nwidth = 0.04", "\nwidth = " + exact(width));
}

// The bed depth of n grains of 4 mm at the nominal packing in a hopper `width` wide, 12 mm thick, m.
double depth(int n, double width) { return n * sphere_volume(0.5 * kGeometryD) / (kNominalPacking * width * 0.012); }

TEST(StudyGeometry, ParsesOutletListsAndRefusesWhatIsNotOne) {
  const std::vector<double> w = parse_outlet_widths("4d,0.02,2.5d", kGeometryD, "--outlet");
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[0], 4 * kGeometryD);
  EXPECT_DOUBLE_EQ(w[1], 0.02);
  EXPECT_DOUBLE_EQ(w[2], 2.5 * kGeometryD);
  EXPECT_EQ(outlet_label(0.024, kGeometryD), "outlet_6d");
  EXPECT_EQ(outlet_label(2.5 * kGeometryD, kGeometryD), "outlet_2.5d");
  for (const char* bad : {"4x", "-2d", "d", "nan"}) {
    try {
      parse_outlet_widths(bad, kGeometryD, "--outlet");
      ADD_FAILURE() << bad << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--outlet: \""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not a width"), std::string::npos) << e.what();
    }
  }
  for (const char* empty : {"4d,6d,", "4d,,6d", ",4d", ""}) {
    try {
      parse_outlet_widths(empty, kGeometryD, "--outlet");
      ADD_FAILURE() << empty << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(empty[0] ? "has an empty item" : "no outlet widths"), std::string::npos)
          << e.what();
    }
  }
  // Narrower than a grain: nothing could pass (and "1e-300" would make the folder outlet_2.5e-298d).
  for (const char* narrow : {"1e-300", "0.5d", "0.003"}) {
    try {
      parse_outlet_widths(narrow, kGeometryD, "--outlet");
      ADD_FAILURE() << narrow << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("an outlet is at least one grain diameter (1d = 0.004 m"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(parse_outlet_widths("1d", kGeometryD, "--outlet").size(), 1u);
  try {
    parse_outlet_widths("6d,0.024", kGeometryD, "--outlet");
    ADD_FAILURE() << "the same outlet twice was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("outlet_6d a second time"), std::string::npos) << e.what();
  }
}

TEST(StudyGeometry, KeepsAHopperThatIsWideAndDeepEnough) {
  const Scene base = test::load(hopper_text(600, 0.3));
  EXPECT_NEAR(estimated_bed_depth(base, 600, 0.04), depth(600, 0.04), 1e-12);
  const OutletGeometry g = plan_outlet_geometry(base, 3 * kGeometryD);
  EXPECT_DOUBLE_EQ(g.width, 0.04);
  EXPECT_DOUBLE_EQ(g.height, 0.3);
  EXPECT_EQ(g.grains, 600);
  EXPECT_FALSE(g.widened);
  EXPECT_FALSE(g.grains_added);
  EXPECT_NEAR(g.bed_depth, depth(600, 0.04), 1e-12);
  EXPECT_GT(g.bed_depth, 2.5 * 3 * kGeometryD);
  EXPECT_GT(g.fill_top, g.bed_depth);
  EXPECT_LE(g.fill_top, 0.3);
}

TEST(StudyGeometry, WidensANarrowHopperAndKeepsItsBedAsDeep) {
  const Scene base = test::load(hopper_text(600, 0.5));
  const OutletGeometry g = plan_outlet_geometry(base, 6 * kGeometryD);  // 2.5 D0 = 60 mm > 40 mm
  EXPECT_TRUE(g.widened);
  EXPECT_NEAR(g.width, 0.06, 1e-15);
  EXPECT_EQ(g.grains, 900) << "the grains follow the cross-section";
  EXPECT_FALSE(g.grains_added);
  EXPECT_NEAR(g.bed_depth, depth(600, 0.04), 1e-12);
}

TEST(StudyGeometry, AddsGrainsForABedShallowerThanTheRule) {
  const Scene base = test::load(test::kNamedHopper);  // 60 grains: about 7 mm deep
  const OutletGeometry g = plan_outlet_geometry(base, 3 * kGeometryD);
  EXPECT_TRUE(g.grains_added);
  EXPECT_FALSE(g.widened);
  EXPECT_GE(g.bed_depth, 2.5 * 3 * kGeometryD);
  EXPECT_LT(g.bed_depth, 2.5 * 3 * kGeometryD + depth(1, 0.04)) << "no more grains than the rule needs";
  // A factor of 0.5 asks for nothing more than the scene has.
  EXPECT_EQ(plan_outlet_geometry(base, 3 * kGeometryD, 0.5).grains, 60);
}

TEST(StudyGeometry, RefusesAFillAboveTheWallsNamingWhatToChange) {
  const Scene base = test::load(test::kNamedHopper);  // H = 0.1 m
  try {
    plan_outlet_geometry(base, 8 * kGeometryD);
    FAIL() << "a fill above the walls was taken";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scene.toml: outlet 8d"), std::string::npos) << m;
    EXPECT_NE(m.find("raise hopper.height (now 0.1 m) to at least"), std::string::npos) << m;
  }
}

// What `sandglass run FILE --seed 5` gives for the scene file with the outlet's keys.
TEST(StudyGeometry, AnOutletsSceneIsTheSceneFileWithItsKeys) {
  const Scene base = test::load(hopper_text(600, 0.5));
  const OutletGeometry g = plan_outlet_geometry(base, 6 * kGeometryD);
  const Scene s = outlet_scene(base, g, 5);
  Scene file = test::load(hopper_text(g.grains, 0.5, g.width, g.outlet_width));
  double top = 0;
  ASSERT_TRUE(refill_hopper(file, 5, top));
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.replicas.count, 0);
  EXPECT_EQ(s.outlet_wall, file.outlet_wall);
  ASSERT_EQ(s.walls.size(), file.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const Wall<double>& a = s.walls[w];
    const Wall<double>& b = file.walls[w];
    EXPECT_TRUE(a.kind == b.kind && a.origin == b.origin && a.normal == b.normal && a.axis_u == b.axis_u &&
                a.axis_v == b.axis_v && a.half_u == b.half_u && a.half_v == b.half_v &&
                a.slot_half_width == b.slot_half_width && a.slot_open == b.slot_open && a.material == b.material)
        << "wall " << w;
  }
  ASSERT_EQ(s.grains.size(), file.grains.size());
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    EXPECT_EQ(s.grains[i].position, file.grains[i].position) << "grain " << i;
    EXPECT_EQ(s.grains[i].radius, file.grains[i].radius) << "grain " << i;
  }
  EXPECT_EQ(s.hopper->width, file.hopper->width);
  EXPECT_EQ(s.hopper->outlet_width, file.hopper->outlet_width);
  EXPECT_EQ(s.hopper->grain_count, file.hopper->grain_count);
}

}  // namespace
}  // namespace sg
