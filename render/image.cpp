#include "render/image.h"

// Debian's libstb-dev ships the implementations compiled (libstb), so no STB_*_IMPLEMENTATION here.
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cstdio>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace sg::render {

std::string encode_png(const RgbaImage& image) {
  std::string bytes;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw std::runtime_error("PNG encoding of a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                             " image failed");
  return bytes;
}

void write_png(const std::string& path, const RgbaImage& image) { write_file_atomically(path, encode_png(image)); }

RgbaImage read_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) throw std::runtime_error(path + ": cannot read as PNG (" + stbi_failure_reason() + ")");
  RgbaImage img;
  img.width = w, img.height = h;
  img.pixels.assign(data, data + std::size_t(w) * h * 4);
  stbi_image_free(data);
  return img;
}

PngFrameSink::PngFrameSink(std::string directory, int width, int height)
    : directory_(std::move(directory)), width_(width), height_(height) {
  ensure_directory(directory_);
}

std::string PngFrameSink::path_of(int index) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", index);
  return directory_ + "/" + name;
}

void PngFrameSink::push(const std::uint8_t* rgba, std::size_t stride_bytes, double) {
  RgbaImage frame;
  frame.width = width_, frame.height = height_;
  frame.pixels.resize(std::size_t(width_) * height_ * 4);
  for (int y = 0; y < height_; ++y)
    std::copy(rgba + y * stride_bytes, rgba + y * stride_bytes + std::size_t(width_) * 4,
              frame.pixels.begin() + std::ptrdiff_t(y) * width_ * 4);
  write_png(path_of(next_++), frame);
}

}  // namespace sg::render
