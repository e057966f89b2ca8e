// sandglass_movie_bench: how fast the movie encoder takes frames (docs/benchmarks.md).
//
// The frames are synthetic but look like a render of a discharge: a dense packing of shaded grains
// (d = 12 px by default) coloured by a random speed, flowing down fastest in the middle (up to 6 px a
// frame) and not at all at the side walls, in vertical bands of 16 px that shear past each other. The
// grains are drawn once into a texture two frames tall with a period of one frame; a frame is composed
// by copying each band's rows from its own offset (about a millisecond, timed and reported apart), so
// the wall time from the first push() to the end of finish() is nearly all the encoder's (copy into
// the queue, RGBA → yuv420p, x264, MP4).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "render/movie/movie_encoder.h"

namespace {

// A perceptual-looking ramp from dark blue through green to yellow (viridis' end points), t in [0, 1].
void ramp_colour(double t, double rgb[3]) {
  const double stops[3][3] = {{68, 1, 84}, {33, 145, 140}, {253, 231, 37}};
  const int i = t < 0.5 ? 0 : 1;
  const double u = t < 0.5 ? 2 * t : 2 * t - 1;
  for (int c = 0; c < 3; ++c) rgb[c] = stops[i][c] + u * (stops[i + 1][c] - stops[i][c]);
}

// Frame k: band b (16 px wide) shows the texture moved down by speed(b) · k pixels, the speed falling
// from `max_speed_px` at the centre to 0 at the sides (a parabola, as across a hopper's outlet flow).
void compose_frame(const std::vector<std::uint8_t>& texture, int width, int height, int max_speed_px, int k,
                   std::vector<std::uint8_t>& frame) {
  constexpr int kBand = 16;  // pixels
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  std::vector<int> offsets;  // rows into the texture, per band
  for (int x0 = 0; x0 < width; x0 += kBand) {
    const double u = 2.0 * (x0 + 0.5 * kBand) / width - 1;  // -1 … 1 across the frame
    const int speed = static_cast<int>(std::lround(max_speed_px * std::max(0.0, 1 - u * u)));
    offsets.push_back(height - static_cast<int>((static_cast<long long>(k) * speed) % height));
  }
  // Row by row, so that both frames are read and written in order.
  for (int y = 0; y < height; ++y)
    for (std::size_t b = 0; b < offsets.size(); ++b) {
      const int x0 = static_cast<int>(b) * kBand;
      const std::size_t bytes = static_cast<std::size_t>(std::min(kBand, width - x0)) * 4;
      std::memcpy(&frame[y * stride + x0 * 4], &texture[(y + offsets[b]) * stride + x0 * 4], bytes);
    }
}

// Grains on a jittered hexagonal lattice, vertically periodic with period `height`, drawn into
// 2 · height rows of `width` RGBA pixels.
std::vector<std::uint8_t> grain_texture(int width, int height, double diameter_px, unsigned seed) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * 2 * height * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {  // dark background
    rgba[i] = 24, rgba[i + 1] = 26, rgba[i + 2] = 30, rgba[i + 3] = 255;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.06, 0.06), speed(0.0, 1.0);
  const double r = 0.5 * diameter_px, row_step = diameter_px * std::sqrt(3.0) / 2;
  const int rows = static_cast<int>(height / row_step);  // whole rows per period
  const double period_step = static_cast<double>(height) / rows;
  for (int row = 0; row < rows; ++row) {
    for (double x = (row % 2) * r; x < width + r; x += diameter_px) {
      const double cx = x + jitter(rng) * diameter_px, cy = row * period_step + jitter(rng) * diameter_px;
      double base[3];
      ramp_colour(speed(rng), base);
      for (int copy = -1; copy <= 2; ++copy) {  // the grain and its periodic images
        const double py = cy + copy * height;
        for (int y = static_cast<int>(py - r); y <= static_cast<int>(py + r) + 1; ++y) {
          if (y < 0 || y >= 2 * height) continue;
          for (int px = static_cast<int>(cx - r); px <= static_cast<int>(cx + r) + 1; ++px) {
            if (px < 0 || px >= width) continue;
            const double dx = (px + 0.5 - cx) / r, dy = (y + 0.5 - py) / r, rr = dx * dx + dy * dy;
            if (rr > 1) continue;
            // Lambert shading of a sphere lit from the upper left.
            const double nz = std::sqrt(1 - rr), light = std::max(0.0, -0.4 * dx - 0.5 * dy + 0.77 * nz);
            std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + px) * 4];
            for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::min(255.0, base[c] * (0.25 + 0.85 * light)));
          }
        }
      }
    }
  }
  return rgba;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Times the movie encoder on synthetic 1080p frames of grains (docs/benchmarks.md)"};
  sg::render::MovieSettings s;
  s.width = 1920;
  s.height = 1080;
  int frames = 300;
  double diameter_px = 12;
  int speed_px = 6;
  bool keep = false;
  s.path = (std::filesystem::temp_directory_path() / "sandglass_movie_bench.mp4").string();
  app.add_option("--frames", frames, "Frames to encode")->check(CLI::Range(1, 100000));
  app.add_option("--width", s.width, "Frame width, pixels (even)");
  app.add_option("--height", s.height, "Frame height, pixels (even)");
  app.add_option("--fps", s.fps, "Frames per second of the movie");
  app.add_option("--crf", s.crf, "x264 constant rate factor (0–51)");
  app.add_option("--preset", s.preset, "x264 preset");
  app.add_option("--threads", s.threads, "x264 threads (0: x264 chooses)");
  app.add_option("--queue", s.queue_frames, "Frames the queue holds");
  app.add_option("--grain", diameter_px, "Grain diameter, pixels")->check(CLI::Range(2.0, 200.0));
  app.add_option("--speed", speed_px, "Fastest downward motion (centre), pixels per frame")->check(CLI::Range(0, 1000));
  app.add_option("--out", s.path, "Movie to write (default: a file in the temp folder, removed afterwards)");
  app.add_flag("--keep", keep, "Keep the movie");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto problems = s.validate();
    if (!problems.empty()) {
      for (const auto& p : problems) std::fprintf(stderr, "error: %s\n", p.c_str());
      return 2;
    }
    const std::vector<std::uint8_t> texture = grain_texture(s.width, s.height, diameter_px, 12345);
    const std::size_t stride = static_cast<std::size_t>(s.width) * 4;

    std::vector<std::uint8_t> frame(texture.size() / 2);
    double compose_s = 0;

    const auto start = std::chrono::steady_clock::now();
    sg::render::MovieEncoder encoder(s);
    for (int k = 0; k < frames; ++k) {
      const auto compose_start = std::chrono::steady_clock::now();
      compose_frame(texture, s.width, s.height, speed_px, k, frame);
      compose_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - compose_start).count();
      encoder.push(frame.data(), stride, static_cast<double>(k) / s.fps);
    }
    encoder.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const auto st = encoder.stats();
    const double mib = static_cast<double>(std::filesystem::file_size(s.path)) / (1024.0 * 1024.0);
    std::printf("frames %d  size %dx%d  preset %s  crf %d  threads %d (hardware threads %u)  queue %d\n", frames,
                s.width, s.height, s.preset.c_str(), s.crf, s.threads, std::thread::hardware_concurrency(),
                s.queue_frames);
    std::printf("wall %.3f s  encoder %.1f frames/s  composing %.2f ms a frame  push: %.2f ms copy a frame, "
                "blocked %lld times for %.3f s  file %.2f MiB (%.2f Mbit/s)\n",
                wall, frames / wall, 1e3 * compose_s / frames, 1e3 * st.copy_s / frames, static_cast<long long>(st.blocked_pushes), st.blocked_s,
                mib, mib * 8 * 1.048576 * s.fps / frames);
    if (!keep) std::filesystem::remove(s.path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
