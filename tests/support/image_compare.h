// Image regression support for the renderer's tests: a tolerance metric between two RGBA8 images, a
// diff image, and the golden-file check (SANDGLASS_BLESS=1 rewrites the goldens instead of comparing).
#pragma once

#include <string>

#include "render/image.h"

namespace sg::test {

struct ImageTolerance {
  int pixel_threshold = 24;          // a pixel is "bad" when a channel differs by more than this (0…255)
  double bad_pixel_budget = 0.005;   // fraction of bad pixels allowed
  double mean_budget = 1.5;          // mean absolute channel difference allowed
};

struct ImageDifference {
  bool same_size = false;
  long bad_pixels = 0;
  double bad_fraction = 0;
  double mean_abs = 0;   // over all channels of all pixels
  int max_abs = 0;
  bool within(const ImageTolerance& t) const {
    return same_size && bad_fraction <= t.bad_pixel_budget && mean_abs <= t.mean_budget;
  }
  std::string describe() const;
};

ImageDifference compare_images(const render::RgbaImage& expected, const render::RgbaImage& actual,
                               const ImageTolerance& tolerance);
// Per pixel: grey where equal, red scaled by the largest channel difference where not.
render::RgbaImage difference_image(const render::RgbaImage& expected, const render::RgbaImage& actual);

// Compares `actual` with tests/render/golden/<name>.png. With SANDGLASS_BLESS=1 writes the golden and
// passes. On a mismatch writes <name>.actual.png and <name>.diff.png into `failure_dir` and returns a
// message naming them; an empty string means the image matched.
std::string check_against_golden(const std::string& name, const render::RgbaImage& actual,
                                 const ImageTolerance& tolerance, const std::string& failure_dir);

}  // namespace sg::test
