// Synthetic frames for the movie tests: three coloured squares moving over a grey background, so
// that a decoded frame can be told from its neighbours and its colours checked. In 320×240 frames the
// squares do not overlap during the first 45 frames.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace sg::test {

struct MovingSquare {
  int x0, y0;        // top-left corner in frame 0, pixels
  int dx, dy;        // motion, pixels per frame
  std::uint8_t rgb[3];
};

inline const std::vector<MovingSquare>& moving_squares() {
  static const std::vector<MovingSquare> squares = {
      {20, 30, 3, 0, {220, 40, 40}}, {250, 10, 0, 2, {40, 200, 60}}, {200, 140, -2, -1, {50, 80, 230}}};
  return squares;
}
constexpr int kSquareSide = 48;                         // pixels
constexpr std::uint8_t kBackground[3] = {70, 70, 70};  // grey

// Frame k as RGBA8, `stride_bytes` per row (≥ 4 · width; the padding is filled with 0xEE, which must
// never show up in the movie).
inline std::vector<std::uint8_t> moving_squares_frame(int width, int height, int k, std::size_t stride_bytes) {
  std::vector<std::uint8_t> rgba(stride_bytes * height, 0xEE);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* c = kBackground;
      for (const auto& s : moving_squares()) {
        const int sx = s.x0 + s.dx * k, sy = s.y0 + s.dy * k;
        if (x >= sx && x < sx + kSquareSide && y >= sy && y < sy + kSquareSide) c = s.rgb;
      }
      std::uint8_t* p = &rgba[y * stride_bytes + 4 * x];
      p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
    }
  return rgba;
}

// Pseudo-random noise (hard for the encoder: large frames, slow to encode), RGBA8, packed rows.
inline std::vector<std::uint8_t> noise_frame(int width, int height, unsigned seed) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  unsigned state = seed * 2654435761u + 1;
  for (auto& b : rgba) {
    state = state * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(state >> 24);
  }
  return rgba;
}

}  // namespace sg::test
