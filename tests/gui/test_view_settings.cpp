#include <gtest/gtest.h>

#include "gui/live_plots.h"
#include "gui/view_settings.h"

namespace sg::gui {

TEST(ViewSettings, WheelZoomKeepsThePointUnderTheCursor) {
  ViewSettings v;
  v.pan_x = 12, v.pan_y = -7;
  const int w = 800, h = 600;
  const double x = 610, y = 150;
  // The unzoomed pixel q under the cursor: x = c + pan + zoom (q − c).
  const double qx = 0.5 * w + (x - 0.5 * w - v.pan_x) / v.zoom, qy = 0.5 * h + (y - 0.5 * h - v.pan_y) / v.zoom;
  v.scroll(3, x, y, w, h);
  EXPECT_NEAR(v.zoom, std::pow(1.15, 3), 1e-12);
  EXPECT_NEAR(0.5 * w + v.pan_x + v.zoom * (qx - 0.5 * w), x, 1e-9);
  EXPECT_NEAR(0.5 * h + v.pan_y + v.zoom * (qy - 0.5 * h), y, 1e-9);
  for (int k = 0; k < 100; ++k) v.scroll(5, x, y, w, h);
  EXPECT_DOUBLE_EQ(v.zoom, 100.0);
}

TEST(ViewSettings, DragPansTheFrontViewAndTurnsTheOrbit) {
  ViewSettings v;
  v.drag(10, -4, false);
  EXPECT_EQ(v.pan_x, 10);
  EXPECT_EQ(v.pan_y, -4);
  v.drag(10, 1000, true);
  EXPECT_DOUBLE_EQ(v.azimuth, 26.0);
  EXPECT_DOUBLE_EQ(v.elevation, 89.0);
  v.reset_camera();
  EXPECT_EQ(v.pan_x, 0);
  EXPECT_EQ(v.zoom, 1);
  EXPECT_EQ(v.elevation, 20);
}

TEST(ViewSettings, ViewOptionsCarryTheSettings) {
  ViewSettings v;
  v.auto_speed_range = false, v.speed_min = 0.2, v.speed_max = 1.2, v.free_fall = false, v.zoom = 2;
  const render::ViewOptions o = v.view_options(640, 480, false);
  ASSERT_TRUE(o.speed_range.has_value());
  EXPECT_EQ(o.speed_range->max, 1.2);
  EXPECT_FALSE(o.highlight_free_fall);
  EXPECT_EQ(o.camera, render::ViewOptions::CameraKind::Front);
  EXPECT_EQ(v.view_options(640, 480, true).camera, render::ViewOptions::CameraKind::Orbit);
  EXPECT_EQ(o.zoom, 2);
  // A typed max below the min: the automatic range meanwhile, the box stays unticked, the panel says why.
  EXPECT_TRUE(v.speed_range_problem().empty());
  v.speed_max = 0.1;
  EXPECT_FALSE(v.view_options(640, 480, false).speed_range.has_value());
  EXPECT_FALSE(v.auto_speed_range);
  EXPECT_NE(v.speed_range_problem().find("max speed must be above min speed"), std::string::npos);
  v.speed_max = 0.5;
  ASSERT_TRUE(v.view_options(640, 480, false).speed_range.has_value());
  EXPECT_EQ(v.view_options(640, 480, false).speed_range->max, 0.5);
}

TEST(LivePlots, FlowRateIsTheSlopeOfTheDischargedMass) {
  std::vector<TimeSeriesRow> rows(4);
  for (int i = 0; i < 4; ++i) {
    rows[i].time = 0.01 * i;
    rows[i].discharged_mass = i < 2 ? 0.0 : 0.003 * (i - 1);  // 0, 0, 3 g, 6 g
    rows[i].grains_in_hopper = 100 - i;
    rows[i].kinetic_translational = 1.0, rows[i].kinetic_rotational = 0.5;
  }
  const LivePlots p = live_plots(rows);
  ASSERT_EQ(p.flow_rate.size(), 4u);
  EXPECT_FLOAT_EQ(p.flow_rate[0], 0.0f);
  EXPECT_FLOAT_EQ(p.flow_rate[1], 0.0f);
  EXPECT_FLOAT_EQ(p.flow_rate[2], 0.3f);
  EXPECT_FLOAT_EQ(p.flow_rate[3], 0.3f);
  EXPECT_FLOAT_EQ(p.kinetic_energy[3], 1.5f);
  const LivePlots last = live_plots(rows, 2);
  EXPECT_EQ(last.time.size(), 2u);
  EXPECT_FLOAT_EQ(last.grains_in_hopper[0], 98.0f);
  EXPECT_FLOAT_EQ(last.flow_rate[0], 0.3f);  // the slope still uses the row before
}

}  // namespace sg::gui
