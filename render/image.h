// RGBA8 images (top row first), PNG files, and the PNG-frames sink (render/frame_sink.h; the movie
// encoder, render/movie, is the other sink).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/frame_sink.h"

namespace sg::render {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // height × width × 4, top row first

  const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * 4]; }
  std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * 4]; }
};

// PNG bytes of `image` (stb_image_write).
std::string encode_png(const RgbaImage& image);
// Writes a PNG atomically (temporary file, then rename); throws std::runtime_error naming the path.
void write_png(const std::string& path, const RgbaImage& image);
// Reads an 8-bit PNG as RGBA (stb_image); throws std::runtime_error naming the path.
RgbaImage read_png(const std::string& path);

// frame_000000.png, frame_000001.png, … in `directory` (created if missing).
class PngFrameSink : public FrameSink {
 public:
  PngFrameSink(std::string directory, int width, int height);
  int width() const override { return width_; }
  int height() const override { return height_; }
  void push(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s) override;
  void finish() override {}
  int frames_written() const { return next_; }
  std::string path_of(int index) const;

 private:
  std::string directory_;
  int width_, height_;
  int next_ = 0;
};

}  // namespace sg::render
