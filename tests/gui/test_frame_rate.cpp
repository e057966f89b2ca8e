// The run panel's readout (frames and steps per second over half-second windows) and the panels' scale.
#include "gui/frame_rate.h"

#include <gtest/gtest.h>

#include "gui/view_settings.h"

namespace sg::gui {
namespace {

TEST(FrameRate, CountsFramesAndStepsOverHalfSecondWindows) {
  FrameRate r;
  EXPECT_EQ(r.frames_per_second(), 0);
  std::uint64_t steps = 1000;
  // 60 frames/s, 100 steps a frame, for 2 s.
  for (int k = 0; k <= 120; ++k, steps += 100) r.tick(10.0 + k / 60.0, steps);
  EXPECT_NEAR(r.frames_per_second(), 60.0, 1e-6);
  EXPECT_NEAR(r.steps_per_second(), 6000.0, 1e-6);
  // Paused: frames go on, steps stop; a reset to step 0 reads as no steps, never as a huge rate.
  for (int k = 121; k <= 180; ++k) r.tick(10.0 + k / 60.0, steps);
  EXPECT_NEAR(r.steps_per_second(), 0.0, 1e-9);
  for (int k = 181; k <= 240; ++k) r.tick(10.0 + k / 60.0, 0);
  EXPECT_EQ(r.steps_per_second(), 0.0);
}

TEST(UiScale, ThePanelsGrowWithTallWindowsOnly) {
  EXPECT_EQ(ui_scale(720), 1.0);
  EXPECT_EQ(ui_scale(1000), 1.0);
  EXPECT_DOUBLE_EQ(ui_scale(2160), 2.16);
  EXPECT_EQ(ui_scale(9000), 3.0);
}

}  // namespace
}  // namespace sg::gui
