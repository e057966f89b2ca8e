// RGBA8 images (top row first), PNG files, and the sinks that consume rendered frames: PNG frames now,
// a movie encoder later, both taking the same RgbaImage.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// Consumes rendered frames in order; `time` is the simulated time of the frame, s.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void consume(const RgbaImage& frame, double time) = 0;
  // After the last frame (flush, close); the default does nothing.
  virtual void finish() {}
};

// frame_000000.png, frame_000001.png, … in `directory` (created if missing).
class PngFrameSink : public FrameSink {
 public:
  explicit PngFrameSink(std::string directory);
  void consume(const RgbaImage& frame, double time) override;
  int frames_written() const { return next_; }
  std::string path_of(int index) const;

 private:
  std::string directory_;
  int next_ = 0;
};

}  // namespace sg::render
