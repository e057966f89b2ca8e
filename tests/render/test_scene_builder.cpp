// The GL-free stage: camera framing, wall meshes, overlay geometry and the frame description.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/hopper_builder.h"
#include "render/overlay_geometry.h"
#include "render/scene_builder.h"
#include "render/wall_mesh.h"

namespace sg::render {
namespace {

Scene small_hopper_scene() {
  Scene s;
  s.name = "small";
  HopperSpec h;
  h.width = 0.16, h.thickness = 0.012, h.height = 0.3, h.outlet_width = 0.024, h.removal_depth = 0.012;
  s.hopper = h;
  s.outlet_wall = build_hopper_walls(h, s.walls);
  return s;
}

TEST(Camera, FrontViewFitsTheBoundsIntoTheAreaWithXRightAndZUp) {
  const Bounds3 b{{-0.08, 0, -0.012}, {0.08, 0.012, 0.3}};
  const PixelRect area{0, 0, 1000, 600};
  const Camera c = front_view_camera(b, 1200, 600, area, 0.05);
  const glm::dvec3 lo = c.to_pixel({-0.08, 0.006, -0.012}), hi = c.to_pixel({0.08, 0.006, 0.3});
  EXPECT_LT(lo.x, hi.x);  // x to the right
  EXPECT_GT(lo.y, hi.y);  // z up (pixel y grows downwards)
  // The taller extent (z) fills the height less the margin: 0.312 m over 600 / 1.1 px.
  EXPECT_NEAR(lo.y - hi.y, 600 / 1.1, 0.5);
  const glm::dvec3 centre = c.to_pixel(b.centre());
  EXPECT_NEAR(centre.x, 500, 1e-6);
  EXPECT_NEAR(centre.y, 300, 1e-6);
  // Depth: the front of the box is nearer than its back.
  EXPECT_LT(c.to_pixel({0, 0, 0.1}).z, c.to_pixel({0, 0.012, 0.1}).z);
}

TEST(Camera, OrbitCameraKeepsTheBoundingSphereInsideTheArea) {
  const Bounds3 b{{-0.03, -0.03, -0.01}, {0.03, 0.03, 0.1}};
  const PixelRect area{0, 0, 800, 600};
  const Camera c = orbit_camera(b, 1000, 600, area, 30, 20, 30);
  EXPECT_FALSE(c.orthographic);
  const glm::dvec3 centre = c.to_pixel(b.centre());
  EXPECT_NEAR(centre.x, 400, 1e-6);
  EXPECT_NEAR(centre.y, 300, 1e-6);
  for (double x : {b.lo.x, b.hi.x})
    for (double y : {b.lo.y, b.hi.y})
      for (double z : {b.lo.z, b.hi.z}) {
        const glm::dvec3 p = c.to_pixel({x, y, z});
        EXPECT_GT(p.x, 0);
        EXPECT_LT(p.x, 800);
        EXPECT_GT(p.y, 0);
        EXPECT_LT(p.y, 600);
        EXPECT_GT(p.z, -1);
        EXPECT_LT(p.z, 1);
      }
}

TEST(WallMesh, FrontViewLeavesOutTheFrontWallAndShowsTheClosedGate) {
  const Scene s = small_hopper_scene();
  const SceneGeometry g = scene_geometry(s);
  const glm::dvec3 to_camera(0, -1, 0);
  const WallStyle style;
  std::vector<MeshVertex> front, back, bottom_closed, bottom_open;
  append_wall_mesh(s.walls[2], g.bounds, to_camera, style, front);  // y = 0, normal +y: faces away
  append_wall_mesh(s.walls[3], g.bounds, to_camera, style, back);
  EXPECT_TRUE(front.empty());
  ASSERT_EQ(back.size(), 36u);  // a slab: 6 faces × 2 triangles
  EXPECT_EQ(back[0].colour.r, style.panel.r);
  Wall<double> bottom = s.walls[s.outlet_wall];
  append_wall_mesh(bottom, g.bounds, to_camera, style, bottom_closed);
  bottom.slot_open = true;
  append_wall_mesh(bottom, g.bounds, to_camera, style, bottom_open);
  EXPECT_EQ(bottom_closed.size(), 3 * 36u);  // two plates and the gate
  EXPECT_EQ(bottom_open.size(), 2 * 36u);
  EXPECT_EQ(bottom_closed.back().colour.r, style.gate.r);
  // The open slot: no vertex strictly inside |x| < D0/2.
  for (const MeshVertex& v : bottom_open) EXPECT_FALSE(std::fabs(v.x) < 0.012 - 1e-6) << v.x;
}

TEST(OverlayGeometry, ThickPolylineIsTwoTrianglesPerSegmentOfTheGivenWidth) {
  std::vector<OverlayVertex> out;
  append_thick_polyline({{10, 50}, {60, 50}, {110, 50}}, 4, false, {255, 255, 255, 255}, out);
  ASSERT_EQ(out.size(), 2 * 2 * 3u);
  float ymin = 1e9f, ymax = -1e9f;
  for (const auto& v : out) ymin = std::min(ymin, v.y), ymax = std::max(ymax, v.y);
  EXPECT_FLOAT_EQ(ymin, 48.0f);
  EXPECT_FLOAT_EQ(ymax, 52.0f);
  // A right-angle corner: the miter reaches √2 × half width from the corner point.
  out.clear();
  append_thick_polyline({{0, 0}, {100, 0}, {100, 100}}, 10, false, {255, 255, 255, 255}, out);
  double far = 0;
  for (const auto& v : out) {
    const double d = std::hypot(v.x - 100.0, v.y - 0.0);
    if (d < 20) far = std::max(far, d);  // the joint's vertices, not the far ends
  }
  EXPECT_NEAR(far, 5 * std::sqrt(2.0), 1e-4);
}

TEST(SceneBuilder, ArchIsProjectedOntoTheFrameAndTheColourBarUsesTheRange) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  ViewOptions o;
  o.width = 640, o.height = 360;
  FrameInfo f;
  f.time = 1.5;
  Polyline arch;
  arch.points = {{-0.012, 0}, {0, 0.012}, {0.012, 0}};
  f.arch = arch;
  const RenderScene without = build_render_scene(g, o, FrameInfo{}, 0.8);
  const RenderScene with = build_render_scene(g, o, f, 0.8);
  // The polyline (2 segments, 2 triangles each) and the backing of its label (a panel).
  EXPECT_EQ(with.overlay_triangles.size() - without.overlay_triangles.size(), 2 * 2 * 3u);
  EXPECT_EQ(with.panels.size() - without.panels.size(), 1u);
  EXPECT_TRUE(with.camera.orthographic);
  // Auto: a round number above √(2 g D0) = 0.69 m/s, whatever the frame's fastest grain.
  EXPECT_DOUBLE_EQ(with.grains.speed_range.max, auto_range(std::sqrt(2 * 9.81 * 0.024)).max);
  bool has_time = false, has_units = false;
  for (const auto& l : with.labels) has_time |= l.text == "t = 1.500 s", has_units |= l.text == "m/s";
  EXPECT_TRUE(has_time);
  EXPECT_TRUE(has_units);
  // The arch is labelled with its height in outlet widths (apex 12 mm over D0 = 24 mm); where there is
  // none, the frame says why.
  bool labelled = false;
  for (const auto& l : with.labels) labelled |= l.text == "free-fall arch h = 0.50 D0";
  EXPECT_TRUE(labelled);
  FrameInfo none;
  none.arch_note = "arch: none yet (3 samples)";
  bool noted = false;
  for (const auto& l : build_render_scene(g, o, none, 0.8).labels) noted |= l.text == none.arch_note;
  EXPECT_TRUE(noted);
  ViewOptions fixed = o;
  fixed.speed_range = ColourRange{0, 3};
  EXPECT_DOUBLE_EQ(build_render_scene(g, fixed, f, 0.8).grains.speed_range.max, 3.0);
}

int gate_vertices(const RenderScene& rs) {
  const Rgba8 gate = WallStyle{}.gate;
  int n = 0;
  for (const MeshVertex& v : rs.wall_triangles)
    n += v.colour.r == gate.r && v.colour.g == gate.g && v.colour.b == gate.b;
  return n;
}

TEST(SceneBuilder, TheGateIsDrawnOnlyWhileTheOutletIsClosed) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  EXPECT_EQ(g.outlet_wall, small_hopper_scene().outlet_wall);
  ViewOptions o;
  FrameInfo f;
  f.outlet_open = false;
  EXPECT_EQ(gate_vertices(build_render_scene(g, o, f, 0.5)), 36);  // one slab
  f.outlet_open = true;
  const RenderScene open = build_render_scene(g, o, f, 0.5);
  EXPECT_EQ(gate_vertices(open), 0);
  // Nothing of the bottom across the slot, |x| < D0/2, near z = 0.
  for (const MeshVertex& v : open.wall_triangles)
    EXPECT_FALSE(std::fabs(v.x) < 0.012 - 1e-6 && std::fabs(v.z) < 0.005) << v.x << " " << v.z;
}

TEST(SceneBuilder, TheAutoSpeedRangeIsTheSameInEveryFrameAndFasterGrainsAreMarked) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  EXPECT_NEAR(g.speed_scale, std::sqrt(2 * 9.81 * 0.024), 1e-12);
  ViewOptions o;
  const RenderScene slow = build_render_scene(g, o, FrameInfo{}, 0.05);   // the settled bed
  const RenderScene fast = build_render_scene(g, o, FrameInfo{}, 2.5);    // a recycled grain falling
  const RenderScene unknown = build_render_scene(g, o, FrameInfo{}, -1);  // speeds on the GPU
  EXPECT_EQ(slow.grains.speed_range.max, fast.grains.speed_range.max);
  EXPECT_EQ(slow.grains.speed_range.max, unknown.grains.speed_range.max);
  EXPECT_GT(slow.grains.speed_range.max, 0.05);
  EXPECT_LT(slow.grains.speed_range.max, 2.5);
  // The "faster" triangle on top of the bar: one triangle more.
  EXPECT_EQ(fast.overlay_triangles.size(), slow.overlay_triangles.size() + 3);
  EXPECT_EQ(unknown.overlay_triangles.size(), fast.overlay_triangles.size());
  // A scene of grains alone: the free fall over the framed height, or the fastest grain if faster.
  Scene particles;
  std::vector<GrainInstance> grains(2);
  grains[0].radius = grains[1].radius = 0.01;
  grains[1].z = 0.49, grains[1].vx = 4.0f;
  EXPECT_NEAR(scene_geometry(particles, grains.data(), 2).speed_scale, 4.0, 1e-6);
  grains[1].vx = 0.5f;
  EXPECT_NEAR(scene_geometry(particles, grains.data(), 2).speed_scale, std::sqrt(2 * 9.81 * 0.51), 1e-6);
}

TEST(SceneBuilder, HudAndColourBarNeitherCoverTheHopperNorLeaveTheFrame) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  FrameInfo f;
  f.grains_in_hopper = 3000, f.flow_rate = 0.1;
  for (const auto& [w, h] : {std::pair{320, 180}, {600, 1000}, {1280, 720}, {1920, 1080}, {400, 400}}) {
    ViewOptions o;
    o.width = w, o.height = h;
    const RenderScene rs = build_render_scene(g, o, f, 2.0);
    // The hopper's corners in pixels against the HUD's labels (their text runs about 0.55 em a character).
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (double x : {g.bounds.lo.x, g.bounds.hi.x})
      for (double z : {g.bounds.lo.z, g.bounds.hi.z}) {
        const glm::dvec3 p = rs.camera.to_pixel({x, g.bounds.centre().y, z});
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      }
    EXPECT_GE(x0, 0) << w << "x" << h;
    EXPECT_LE(x1, w) << w << "x" << h;
    EXPECT_GE(y0, 0) << w << "x" << h;
    EXPECT_LE(y1, h) << w << "x" << h;
    for (const TextLabel& l : rs.labels) {
      const double right = l.anchor == TextLabel::Anchor::Left ? l.x + 0.55 * l.size * l.text.size() : l.x;
      EXPECT_LE(right, w + 1e-9) << "\"" << l.text << "\" leaves a " << w << "x" << h << " frame";
      EXPECT_GE(l.y, 0) << l.text;
      EXPECT_LE(l.y + l.size, h) << l.text;
      if (l.x < x0 - 1) continue;  // beside the hopper
      const bool hud_line = l.x < 0.5 * w && l.y < 0.5 * h;
      if (hud_line) EXPECT_LE(l.y + l.size, y0 + 1) << "\"" << l.text << "\" over the hopper at " << w << "x" << h;
    }
  }
}

TEST(SceneBuilder, TheHeatMapIsTranslucentOverTheGrainsWithItsOwnBarAndHatchedSparseCells) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  ViewOptions o;
  FrameInfo f;
  Grid2D grid;
  grid.x0 = -0.02, grid.z0 = 0, grid.cell = 0.01, grid.nx = 4, grid.nz = 1;
  grid.value = {0, 3, 6, 9};  // contacts per grain; the last above the range
  grid.valid = {1, 1, 1, 0};  // too few samples in the last cell
  f.heat_map = grid;
  f.heat_map_title = "contacts per grain";
  f.heat_map_range = {0, 6};
  const RenderScene rs = build_render_scene(g, o, f, 0.5);
  ASSERT_TRUE(rs.heat_map.has_value());
  const std::vector<std::uint8_t>& t = rs.heat_map->texels;
  const Rgba8 top = to_rgba8(sample_colour_map(ColourMap::Turbo, 1.0), 0.62f);
  EXPECT_EQ(t[2 * 4 + 0], top.r);  // 6 of 0 … 6: the top colour
  EXPECT_EQ(t[2 * 4 + 3], top.a);  // translucent, so the grains show through
  EXPECT_LT(top.a, 200);
  EXPECT_EQ(t[3 * 4 + 3], kHatchAlpha);
  bool title = false, mid = false;
  for (const auto& l : rs.labels) title |= l.text == "contacts per grain", mid |= l.text == "3.0" || l.text == "3";
  EXPECT_TRUE(title);
  EXPECT_TRUE(mid);
  // The bar has room below the scene: the hopper's bottom is framed above it.
  const glm::dvec3 bottom = rs.camera.to_pixel({0, g.bounds.centre().y, g.bounds.lo.z});
  EXPECT_LT(bottom.y, o.height - 3.0 * overlay_font(o));
}

TEST(SceneBuilder, ARegionIsFramedInsteadOfTheWholeScene) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  ViewOptions o;
  o.width = 800, o.height = 400, o.hud = false, o.colour_bar = false;
  o.region = ViewOptions::Region{-0.06, 0.06, -0.01, 0.05};  // 5 D0 × 2.5 D0 around the outlet
  const Camera c = build_render_scene(g, o, FrameInfo{}, 0.5).camera;
  // 0.12 m × 0.06 m fills the 2:1 frame but for the margin; its centre is the frame's.
  const glm::dvec3 lo = c.to_pixel({-0.06, 0.006, -0.01}), hi = c.to_pixel({0.06, 0.006, 0.05});
  EXPECT_NEAR(0.5 * (lo.x + hi.x), 400, 1e-6);
  EXPECT_NEAR(0.5 * (lo.y + hi.y), 200, 1e-6);
  EXPECT_GT(hi.x - lo.x, 0.9 * 800);
  EXPECT_LE(hi.x - lo.x, 800);
  o.region = ViewOptions::Region{0.1, 0.0, 0, 1};
  EXPECT_NE(o.validate().at(0).find("--region"), std::string::npos);
}

TEST(SceneBuilder, AFittedFrameIsAsWideAsTheTallHopperNeeds) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());  // 0.16 m × 0.312 m framed: a tall scene
  ViewOptions o;
  o.height = 720, o.hud = false;
  o.width = fitted_width(g, o);
  EXPECT_EQ(o.width % 2, 0);
  EXPECT_LT(o.width, 720);  // portrait, not a half-empty 16:9 frame
  const Camera c = build_render_scene(g, o, FrameInfo{}, 0.5).camera;
  const glm::dvec3 lo = c.to_pixel({g.bounds.lo.x, 0.006, g.bounds.lo.z}),
                   hi = c.to_pixel({g.bounds.hi.x, 0.006, g.bounds.hi.z});
  // The hopper fills the scene area's height and, within 2 px, its width (the margins aside).
  EXPECT_NEAR((hi.x - lo.x) / (lo.y - hi.y), 0.16 / 0.312, 1e-6);
  EXPECT_GT(hi.x - lo.x, 0.9 * scene_area(o).width);
}

TEST(SceneBuilder, TheInsetMagnifiesTheOutletRegionBesideTheHopperWithEveryArchLabelled) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  ViewOptions o;
  o.height = 720, o.inset = true;
  o.width = fitted_width(g, o);  // room for the hopper and the inset beside it
  FrameInfo f;
  Polyline arch;
  arch.points = {{-0.012, 0}, {0, 0.0132}, {0.012, 0}};
  f.arches = {{"free-fall", arch}};
  const RenderScene rs = build_render_scene(g, o, f, 0.5);
  ASSERT_EQ(rs.insets.size(), 1u);
  const PixelRect in = rs.insets[0].rect;
  EXPECT_NEAR(in.width, 2 * in.height, 1e-6);  // 6 D0 × 3 D0
  // Beside the hopper, not over it, and inside the frame.
  const glm::dvec3 right = rs.camera.to_pixel({g.bounds.hi.x, 0.006, 0});
  EXPECT_GT(in.x, right.x);
  EXPECT_LE(in.x + in.width, o.width);
  // The inset's camera: 6 D0 across its width, magnified against the main view.
  const Camera& c = rs.insets[0].camera;
  EXPECT_NEAR(c.to_pixel({0.072, 0.006, 0.012}).x - c.to_pixel({-0.072, 0.006, 0.012}).x, in.width, 1.0);
  bool semicircle = false, free_fall = false, magnified = false;
  for (const auto& l : rs.labels) {
    semicircle |= l.text == "semicircle  h = 0.50 D0";
    free_fall |= l.text == "free-fall  h = 0.55 D0";
    magnified |= l.text.rfind("outlet region, x", 0) == 0;
  }
  EXPECT_TRUE(semicircle);
  EXPECT_TRUE(free_fall);
  EXPECT_TRUE(magnified);
}

TEST(SceneBuilder, ZoomScalesAboutTheImageCentreAndPanShiftsInPixels) {
  const SceneGeometry g = scene_geometry(small_hopper_scene());
  ViewOptions o;
  o.width = 640, o.height = 360;
  const Camera plain = build_render_scene(g, o, FrameInfo{}, 0.8).camera;
  o.zoom = 2.5, o.pan_x_px = 30, o.pan_y_px = -12;
  const Camera moved = build_render_scene(g, o, FrameInfo{}, 0.8).camera;
  for (const glm::dvec3 p : {glm::dvec3(0.02, 0.0, 0.05), glm::dvec3(-0.03, 0.0, 0.11)}) {
    const glm::dvec3 a = plain.to_pixel(p), b = moved.to_pixel(p);
    EXPECT_NEAR(b.x, 320 + 30 + 2.5 * (a.x - 320), 1e-9);
    EXPECT_NEAR(b.y, 180 - 12 + 2.5 * (a.y - 180), 1e-9);
    EXPECT_NEAR(b.z, a.z, 1e-12);
  }
  o.zoom = 0;
  EXPECT_NE(o.validate().at(0).find("zoom"), std::string::npos);
}

TEST(SceneBuilder, ViewOptionsNameTheBadFlag) {
  ViewOptions o;
  o.width = 8;
  o.samples = 32;
  const auto e = o.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("--size 8x720"), std::string::npos);
  EXPECT_NE(e[1].find("--samples 32"), std::string::npos);
}

}  // namespace
}  // namespace sg::render
