// The GL-free stage's 2D annotations: boxes as wide as their text measures, one layout (and one inset
// magnification) for every frame of a run, one colour per arch definition, a legend of what is drawn.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/hopper_builder.h"
#include "render/overlay_geometry.h"
#include "render/scene_builder.h"
#include "render/text_metrics.h"

namespace sg::render {
namespace {

// The default scene's hopper: 0.20 m wide, 0.012 m thick, 0.5 m high, outlet 0.024 m (D0).
SceneGeometry default_hopper() {
  Scene s;
  s.name = "hopper_default";
  HopperSpec h;
  h.width = 0.2, h.thickness = 0.012, h.height = 0.5, h.outlet_width = 0.024, h.removal_depth = 0.012;
  h.sizes.diameter = 0.004;
  s.hopper = h;
  s.outlet_wall = build_hopper_walls(h, s.walls);
  return scene_geometry(s);
}

Polyline semicircle_arch(double d0, double h) {
  Polyline arch;
  for (int k = 0; k <= 16; ++k) {
    const double a = 3.14159265358979 * k / 16;
    arch.points.push_back({0.5 * d0 * std::cos(a), h * d0 * std::sin(a)});
  }
  return arch;
}

// Every label that starts inside a panel ends inside it: the box is at least as wide as the text.
void expect_text_inside_its_panel(const RenderScene& rs, const std::string& where) {
  int boxed = 0;
  for (const TextLabel& l : rs.labels) {
    const double w = text_width(l.text, l.size);
    const double x0 = l.anchor == TextLabel::Anchor::Left    ? l.x
                      : l.anchor == TextLabel::Anchor::Right ? l.x - w
                                                             : l.x - 0.5 * w;
    const double x1 = x0 + w, ym = l.y + 0.5 * l.size;
    for (const TextPanel& p : rs.panels) {
      const PixelRect& r = p.rect;
      if (l.x < r.x || l.x > r.x + r.width || ym < r.y || ym > r.y + r.height) continue;
      ++boxed;
      EXPECT_GE(x0, r.x) << "\"" << l.text << "\" starts left of its box, " << where;
      EXPECT_LE(x1, r.x + r.width) << "\"" << l.text << "\" runs " << x1 - (r.x + r.width) << " px past its box, "
                                   << where;
      EXPECT_LE(r.x + r.width, rs.width + 1e-9) << "a box leaves the frame, " << where;
    }
  }
  EXPECT_GT(boxed, 0) << where;
}

TEST(FrameAnnotations, TextMeasuresWiderForMoreAndLargerText) {
  const double w = text_width("arch: from 0.4 s after opening", 20);
  EXPECT_GT(w, 10 * 20 * 0.4);  // 30 characters of about half an em or more
  EXPECT_LT(w, 30 * 20 * 0.8);
  EXPECT_NEAR(text_width("arch: from 0.4 s after opening", 40), 2 * w, 1e-3 * w);
  EXPECT_GT(text_width("WWW", 20), text_width("iii", 20));
  EXPECT_EQ(text_width("", 20), 0);
}

TEST(FrameAnnotations, TheHudAndTheInsetLegendAreAsWideAsTheirText) {
  const SceneGeometry g = default_hopper();
  FrameInfo f;
  f.time = 0.2, f.grains_in_hopper = 2980;
  f.arch_note = "free-fall arch: from 0.4 s after opening";
  ViewOptions o;
  o.width = 1280, o.height = 720;
  expect_text_inside_its_panel(build_render_scene(g, o, f, 0.5), "HUD at 1280x720");
  FrameInfo later = f;
  later.arch_note.clear();
  later.arch = semicircle_arch(g.outlet_width, 0.54);
  later.arches = {{"free-fall", *later.arch},
                  {"contact-number", semicircle_arch(g.outlet_width, 0.51)},
                  {"velocity", semicircle_arch(g.outlet_width, 0.48)}};
  o.width = 1920, o.height = 1080, o.inset = true;
  const RenderScene rs = build_render_scene(g, o, later, 0.5);
  bool legend = false;
  for (const TextLabel& l : rs.labels) legend |= l.text == "contact-number  h = 0.51 D0";
  EXPECT_TRUE(legend);
  expect_text_inside_its_panel(rs, "inset at 1920x1080");
}

TEST(FrameAnnotations, EveryFrameOfARunIsFramedAlikeWhateverItsHudSays) {
  const SceneGeometry g = default_hopper();
  // The discharge before the statistics have an arch: a note on it (5 lines); later the arch (4 lines).
  FrameInfo early;
  early.time = 0.5, early.grains_in_hopper = 2990, early.flow_rate = 0.1;
  early.arch_note = "free-fall arch: none yet (12 samples)";
  FrameInfo late;
  late.time = 1.8, late.grains_in_hopper = 2980, late.flow_rate = 0.0987;
  late.arch = semicircle_arch(g.outlet_width, 0.54);
  late.arches = {{"free-fall", *late.arch}};
  for (const auto& [w, h] : {std::pair{1920, 1080}, {1280, 720}, {454, 720}, {800, 600}, {1024, 768}, {640, 360}}) {
    ViewOptions o;
    o.width = w, o.height = h, o.inset = true;
    const RenderScene a = build_render_scene(g, o, early, 0.1), b = build_render_scene(g, o, late, 1.2);
    const glm::dvec3 pa = a.camera.to_pixel({0.05, 0.006, 0.1}), pb = b.camera.to_pixel({0.05, 0.006, 0.1});
    EXPECT_NEAR(pa.x, pb.x, 1e-9) << w << "x" << h;
    EXPECT_NEAR(pa.y, pb.y, 1e-9) << w << "x" << h;
    std::string za, zb;
    for (const TextLabel& l : a.labels)
      if (l.text.rfind("outlet region, x", 0) == 0) za = l.text;
    for (const TextLabel& l : b.labels)
      if (l.text.rfind("outlet region, x", 0) == 0) zb = l.text;
    EXPECT_FALSE(za.empty());
    EXPECT_EQ(za, zb) << w << "x" << h;
  }
}

int vertices_of_colour(const RenderScene& rs, Rgba8 c) {
  int n = 0;
  for (const OverlayVertex& v : rs.overlay_triangles)
    n += v.colour.r == c.r && v.colour.g == c.g && v.colour.b == c.b && v.colour.a == c.a;
  return n;
}

TEST(FrameAnnotations, AnArchHasTheColourOfItsDefinitionEverywhere) {
  const SceneGeometry g = default_hopper();
  ViewOptions o;
  o.width = 1920, o.height = 1080, o.inset = true;
  // No free-fall arch yet, but a velocity arch: drawn in the velocity colour, not in the free-fall one.
  FrameInfo f;
  f.arches = {{"velocity", semicircle_arch(g.outlet_width, 0.48)}};
  f.arch_note = "free-fall arch: none yet (76 samples)";
  const RenderScene rs = build_render_scene(g, o, f, 0.5);
  EXPECT_GT(vertices_of_colour(rs, arch_colour("velocity")), 0);
  EXPECT_EQ(vertices_of_colour(rs, arch_colour("free-fall")), 0);
  for (const TextLabel& l : rs.labels)
    if (l.text.rfind("velocity", 0) == 0) EXPECT_EQ(l.colour.b, arch_colour("velocity").b) << l.text;
  // The main view's arch of the contact-number definition: its colour and its name.
  FrameInfo main;
  main.arch = semicircle_arch(g.outlet_width, 0.51);
  main.arch_definition = "contact-number";
  o.inset = false;
  const RenderScene m = build_render_scene(g, o, main, 0.5);
  EXPECT_GT(vertices_of_colour(m, arch_colour("contact-number")), 0);
  bool named = false;
  for (const TextLabel& l : m.labels) named |= l.text == "contact-number arch h = 0.51 D0";
  EXPECT_TRUE(named);
  const auto same = [](Rgba8 a, Rgba8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; };
  EXPECT_FALSE(same(arch_colour("free-fall"), arch_colour("contact-number")));
  EXPECT_FALSE(same(arch_colour("free-fall"), arch_colour("velocity")));
  EXPECT_FALSE(same(arch_colour("velocity"), arch_colour("contact-number")));
}

TEST(FrameAnnotations, TheInsetDrawsInsideItsFrameAndItsLegendNamesOnlyWhatIsDrawn) {
  const SceneGeometry g = default_hopper();
  ViewOptions o;
  o.width = 1920, o.height = 1080, o.inset = true;
  FrameInfo f;
  f.arches = {{"free-fall", semicircle_arch(g.outlet_width, 4.0)},  // rises past the inset's 2.5 D0
              {"velocity", semicircle_arch(g.outlet_width, 0.48)}};
  Polyline far;
  far.points = {{-0.09, 0.2}, {0.09, 0.2}};  // nowhere near the outlet
  f.arches.push_back({"contact-number", far});
  const RenderScene rs = build_render_scene(g, o, f, 0.5);
  ASSERT_EQ(rs.insets.size(), 1u);
  const PixelRect in = rs.insets[0].rect;
  for (const OverlayVertex& v : rs.overlay_triangles) {
    const Rgba8 c = v.colour;
    const bool arch = (c.r == 90 && c.g == 220) || (c.r == 255 && c.g == 170) ||
                      (c.r == 255 && c.g == 255 && c.b == 255);
    if (!arch) continue;
    EXPECT_GE(v.x, in.x - 3) << "an arch's line leaves the inset";
    EXPECT_LE(v.x, in.x + in.width + 3);
    EXPECT_GE(v.y, in.y - 3);
    EXPECT_LE(v.y, in.y + in.height + 3);
  }
  bool free_fall = false, velocity = false, contact = false;
  for (const TextLabel& l : rs.labels) {
    free_fall |= l.text.rfind("free-fall", 0) == 0;
    velocity |= l.text.rfind("velocity", 0) == 0;
    contact |= l.text.rfind("contact-number", 0) == 0;
  }
  EXPECT_TRUE(free_fall);  // its part inside the inset is drawn
  EXPECT_TRUE(velocity);
  EXPECT_FALSE(contact);  // nothing of it is in the inset
}

TEST(FrameAnnotations, ClippingAPolylineKeepsThePartsInside) {
  const PixelRect r{0, 0, 10, 10};
  const auto parts = clip_polyline({{-5, 5}, {5, 5}, {5, 15}, {8, 15}, {8, 5}}, r);
  ASSERT_EQ(parts.size(), 2u);
  ASSERT_EQ(parts[0].size(), 3u);
  EXPECT_DOUBLE_EQ(parts[0][0].x, 0);
  EXPECT_DOUBLE_EQ(parts[0][2].y, 10);
  EXPECT_DOUBLE_EQ(parts[1][0].y, 10);
  EXPECT_DOUBLE_EQ(parts[1][1].y, 5);
  EXPECT_TRUE(clip_polyline({{20, 20}, {30, 30}}, r).empty());
}

// A narrow portrait frame (the small hopper at --size auto:720 is 350 px wide): the heat map's bar
// text at the overlay font, the smallest the frame uses, each label apart from the others and inside.
TEST(FrameAnnotations, TheHeatMapBarIsReadableInANarrowFrame) {
  const SceneGeometry g = default_hopper();
  ViewOptions o;
  o.width = 350, o.height = 720;
  FrameInfo f;
  Grid2D grid;
  grid.x0 = -0.02, grid.z0 = 0, grid.cell = 0.01, grid.nx = 4, grid.nz = 2;
  grid.value.assign(8, 0.5);
  grid.valid.assign(8, 1);
  f.heat_map = grid;
  f.heat_map_title = "free-fall fraction";
  const RenderScene rs = build_render_scene(g, o, f, 0.5);
  std::vector<const TextLabel*> bar;
  for (const TextLabel& l : rs.labels)
    if (l.text == "free-fall fraction" || l.text == "0.0" || l.text == "0.5" || l.text == "1.0") bar.push_back(&l);
  ASSERT_EQ(bar.size(), 4u);
  for (std::size_t a = 0; a < bar.size(); ++a) {
    const TextLabel& l = *bar[a];
    EXPECT_GE(l.size, overlay_font(o) - 1e-6) << l.text;
    const double w = text_width(l.text, l.size), x0 = l.anchor == TextLabel::Anchor::Centre ? l.x - 0.5 * w : l.x;
    EXPECT_GE(x0, 0) << l.text;
    EXPECT_LE(x0 + w, o.width) << l.text;
    EXPECT_LE(l.y + l.size, o.height) << l.text;
    for (std::size_t b = a + 1; b < bar.size(); ++b) {
      const TextLabel& m = *bar[b];
      const double v = text_width(m.text, m.size), y0 = m.anchor == TextLabel::Anchor::Centre ? m.x - 0.5 * v : m.x;
      const bool apart = x0 + w <= y0 || y0 + v <= x0 || l.y + l.size <= m.y || m.y + m.size <= l.y;
      EXPECT_TRUE(apart) << "\"" << l.text << "\" overlaps \"" << m.text << "\"";
    }
  }
}

TEST(FrameAnnotations, CellsOutsideTheShownRegionAreLeftOutOfTheHeatMap) {
  const SceneGeometry g = default_hopper();
  FrameInfo f;
  Grid2D grid;
  grid.x0 = -0.02, grid.z0 = 0, grid.cell = 0.01, grid.nx = 2, grid.nz = 2;
  grid.value = {0.2, 0.4, 1.0, 1.0};
  grid.valid = {1, 1, 1, 0};
  f.heat_map = grid;
  f.heat_map_shown = {1, 1, 0, 0};  // the upper row is above the bed
  const RenderScene rs = build_render_scene(g, ViewOptions{}, f, 0.5);
  ASSERT_TRUE(rs.heat_map.has_value());
  EXPECT_GT(rs.heat_map->texels[3], kHatchAlpha);  // shown
  EXPECT_EQ(rs.heat_map->texels[2 * 4 + 3], 0);    // left out, not hatched
  EXPECT_EQ(rs.heat_map->texels[3 * 4 + 3], 0);    // left out though sparse
  f.heat_map_shown = {1};
  EXPECT_THROW(build_render_scene(g, ViewOptions{}, f, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace sg::render
