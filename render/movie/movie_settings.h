// What the movie encoder writes: the file, the frame size and rate, the H.264 quality, the queue that
// lets encoding run beside the simulation. Plain settings with defaults; validate() lists every problem
// in words a user can act on.
#pragma once

#include <string>
#include <vector>

namespace sg::render {

struct MovieSettings {
  std::string path;               // the movie to write; must end in .mp4 and its folder must exist
  int width = 0;                  // frame width, pixels: even (yuv420p halves the chroma), 16–8192
  int height = 0;                 // frame height, pixels: even, 16–8192
  int fps = 30;                   // frames per second of the movie: frame k is shown at k / fps s
  int crf = 18;                   // x264 constant rate factor, 0–51: lower is sharper and larger;
                                  // 18 keeps the edges of small grains crisp (0 is lossless, which many
                                  // players cannot play)
  std::string preset = "veryfast";// x264 speed/size trade-off (ultrafast … veryslow, placebo): slower
                                  // presets make smaller files of the same quality, not sharper ones
  int threads = 0;                // x264 threads; 0 lets x264 choose (about 1.5 per core)
  int queue_frames = 8;           // frames copied and waiting for the encoder (1–256); each holds
                                  // width · height · 4 bytes (8 MiB at 1920×1080)

  // Every problem with these settings, one sentence each naming the setting and what is allowed; empty
  // when they are usable.
  std::vector<std::string> validate() const;
};

// Checks of the values behind `sandglass run --movie FILE --fps N`, shared by the settings and the
// command line: an empty string when the value is fine, else what is wrong and what is allowed (without
// the flag's name, which the caller adds).
std::string movie_path_problem(const std::string& path);
std::string fps_problem(int fps);

// The x264 presets, fastest first.
const std::vector<std::string>& x264_presets();

}  // namespace sg::render
