#include <gtest/gtest.h>

#include "gui/grain_picking.h"
#include "render/camera.h"

namespace sg::gui {

namespace {

// Grains (x, y, z, r) in mm-sized boxes; ids 10, 11, … in order.
ParticleState grains(const std::vector<std::array<double, 4>>& g) {
  ParticleState s;
  s.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    s.x[i] = g[i][0], s.y[i] = g[i][1], s.z[i] = g[i][2], s.radius[i] = g[i][3];
    s.vx[i] = 0.1 * double(i), s.vy[i] = 0, s.vz[i] = -1;
    s.wx[i] = 0, s.wy[i] = 2, s.wz[i] = 0;
    s.mass[i] = 0.5, s.fx[i] = 1, s.fy[i] = 0, s.fz[i] = -4.905;
    s.id[i] = 10 + int(i), s.contacts[i] = 3, s.material[i] = 0;
  }
  return s;
}

render::Camera front() {
  render::Bounds3 box{{-0.05, -0.01, -0.05}, {0.05, 0.01, 0.05}};
  return render::front_view_camera(box, 400, 400, render::PixelRect{0, 0, 400, 400});
}

}  // namespace

TEST(GrainPicking, TheNearestSurfaceAlongTheRayWins) {
  // Grain 0 is behind grain 1 (the front view looks along +y), grain 2 elsewhere.
  const ParticleState s = grains({{0.0, 0.005, 0.0, 0.004}, {0.001, -0.005, 0.0, 0.004}, {0.03, 0.0, 0.03, 0.004}});
  const ParticleView v = make_host_view(s);
  const render::Camera cam = front();
  const glm::dvec3 p = cam.to_pixel({0.0, 0.0, 0.0});
  EXPECT_EQ(pick_grain(cam, p.x, p.y, v), std::optional<std::size_t>(1));
  const glm::dvec3 q = cam.to_pixel({0.03, 0.0, 0.03});
  EXPECT_EQ(pick_grain(cam, q.x, q.y, v), std::optional<std::size_t>(2));
  // Just outside grain 2's outline, and in empty space.
  const glm::dvec3 edge = cam.to_pixel({0.03 + 0.0045, 0.0, 0.03});
  EXPECT_FALSE(pick_grain(cam, edge.x, edge.y, v).has_value());
  EXPECT_FALSE(pick_grain(cam, 5, 5, v).has_value());
}

TEST(GrainPicking, OrbitCameraRaysHitTheGrainDrawnThere) {
  const ParticleState s = grains({{0.02, 0.0, 0.01, 0.003}, {-0.02, 0.0, -0.01, 0.003}});
  render::Bounds3 box{{-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05}};
  const render::Camera cam = render::orbit_camera(box, 640, 480, render::PixelRect{0, 0, 640, 480}, 40, 25, 30);
  for (std::size_t i = 0; i < 2; ++i) {
    const glm::dvec3 p = cam.to_pixel({s.x[i], s.y[i], s.z[i]});
    EXPECT_EQ(pick_grain(cam, p.x, p.y, make_host_view(s)), std::optional<std::size_t>(i));
  }
}

TEST(GrainPicking, ReportGivesTheStateAndTheOverlappingGrains) {
  // Grain 1 overlaps grain 0 (gap −0.5 mm), grain 2 touches nothing (gap +0.5 mm).
  const ParticleState s = grains({{0.0, 0.0, 0.0, 0.004}, {0.0075, 0.0, 0.0, 0.004}, {-0.0085, 0.0, 0.0, 0.004}});
  const GrainReport r = grain_report(make_host_view(s), 0);
  EXPECT_EQ(r.id, 10);
  EXPECT_EQ(r.partner_ids, std::vector<int>{11});
  EXPECT_EQ(r.partner_index, std::vector<std::size_t>{1});
  EXPECT_DOUBLE_EQ(r.acceleration.x, 2.0);
  EXPECT_DOUBLE_EQ(r.acceleration.z, -9.81);
  EXPECT_DOUBLE_EQ(r.angular_velocity.y, 2.0);
  EXPECT_EQ(r.contacts, 3);
  EXPECT_EQ(report_line(r), "picked grain 10 position 0 0 0 m velocity 0 0 -1 m/s angular_velocity 0 2 0 rad/s "
                            "acceleration 2 0 -9.81 m/s^2 contacts 3 partners 11");
  EXPECT_EQ(report_line(grain_report(make_host_view(s), 2)).substr(report_line(grain_report(make_host_view(s), 2)).size() - 13),
            "partners none");
}

TEST(GrainPicking, RingSurroundsTheGrainOutline) {
  const render::Camera cam = front();
  std::vector<render::OverlayVertex> tris;
  append_grain_ring(cam, {0, 0, 0}, 0.004, 2.0, {255, 255, 255, 255}, tris);
  ASSERT_FALSE(tris.empty());
  EXPECT_EQ(tris.size() % 3, 0u);
  const glm::dvec3 c = cam.to_pixel({0, 0, 0});
  const double outline = cam.to_pixel({0.004, 0, 0}).x - c.x;
  for (const auto& t : tris) {
    const double d = std::hypot(t.x - c.x, t.y - c.y);
    EXPECT_GT(d, outline - 0.01);
    EXPECT_LT(d, outline + 5.0);
  }
}

}  // namespace sg::gui
