#include "support/image_compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "support/paths.h"

namespace sg::test {

std::string ImageDifference::describe() const {
  if (!same_size) return "the images differ in size";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%ld bad pixels (%.3f %%), mean |difference| %.3f, max %d", bad_pixels,
                100 * bad_fraction, mean_abs, max_abs);
  return buf;
}

ImageDifference compare_images(const render::RgbaImage& e, const render::RgbaImage& a, const ImageTolerance& t) {
  ImageDifference d;
  d.same_size = e.width == a.width && e.height == a.height && e.pixels.size() == a.pixels.size();
  if (!d.same_size || e.pixels.empty()) return d;
  double sum = 0;
  const std::size_t pixels = e.pixels.size() / 4;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int diff = std::abs(int(e.pixels[4 * p + c]) - int(a.pixels[4 * p + c]));
      worst = std::max(worst, diff);
      sum += diff;
    }
    d.max_abs = std::max(d.max_abs, worst);
    if (worst > t.pixel_threshold) ++d.bad_pixels;
  }
  d.bad_fraction = double(d.bad_pixels) / double(pixels);
  d.mean_abs = sum / double(e.pixels.size());
  return d;
}

render::RgbaImage difference_image(const render::RgbaImage& e, const render::RgbaImage& a) {
  render::RgbaImage d;
  d.width = std::min(e.width, a.width), d.height = std::min(e.height, a.height);
  d.pixels.assign(std::size_t(d.width) * d.height * 4, 255);
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(e.at(x, y)[c]) - int(a.at(x, y)[c])));
      std::uint8_t* p = d.at(x, y);
      const std::uint8_t grey = std::uint8_t(64 + e.at(x, y)[1] / 4);
      if (worst == 0) p[0] = p[1] = p[2] = grey;
      else p[0] = std::uint8_t(std::min(255, 128 + 4 * worst)), p[1] = p[2] = 0;
    }
  return d;
}

std::string check_against_golden(const std::string& name, const render::RgbaImage& actual, const ImageTolerance& t,
                                 const std::string& failure_dir) {
  const std::string golden = source_dir() + "/tests/render/golden/" + name + ".png";
  const char* bless = std::getenv("SANDGLASS_BLESS");
  if (bless && std::strcmp(bless, "1") == 0) {
    render::write_png(golden, actual);
    std::printf("blessed %s\n", golden.c_str());
    return "";
  }
  if (!std::filesystem::exists(golden))
    return golden + " is missing; render it with SANDGLASS_BLESS=1 (see docs/rendering.md, \"Image tests\")";
  const render::RgbaImage expected = render::read_png(golden);
  const ImageDifference d = compare_images(expected, actual, t);
  if (d.within(t)) return "";
  std::filesystem::create_directories(failure_dir);
  const std::string actual_path = failure_dir + "/" + name + ".actual.png";
  const std::string diff_path = failure_dir + "/" + name + ".diff.png";
  render::write_png(actual_path, actual);
  if (d.same_size) render::write_png(diff_path, difference_image(expected, actual));
  return name + " differs from " + golden + ": " + d.describe() + "; wrote " + actual_path +
         (d.same_size ? " and " + diff_path : "");
}

}  // namespace sg::test
