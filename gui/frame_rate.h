// Frames and simulation steps per second of the GUI's loop, each over the last half second or more of
// wall time (the run panel's readout).
#pragma once

#include <cstdint>

namespace sg::gui {

class FrameRate {
 public:
  // Once per drawn frame: the wall time now, s, and the simulation's step count.
  void tick(double now_s, std::uint64_t steps) {
    if (frames_ < 0) {  // the first frame starts the first window
      start_s_ = now_s, start_steps_ = steps, frames_ = 0;
      return;
    }
    ++frames_;
    const double span = now_s - start_s_;
    if (span < 0.5) return;
    fps_ = frames_ / span;
    sps_ = steps >= start_steps_ ? double(steps - start_steps_) / span : 0.0;  // 0 across a reset
    start_s_ = now_s, start_steps_ = steps, frames_ = 0;
  }
  double frames_per_second() const { return fps_; }  // 0 until half a second has passed
  double steps_per_second() const { return sps_; }

 private:
  double start_s_ = 0;
  std::uint64_t start_steps_ = 0;
  int frames_ = -1;  // -1: no tick yet
  double fps_ = 0, sps_ = 0;
};

}  // namespace sg::gui
