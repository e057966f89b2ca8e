// Perceptual colour maps for grain speed and fields, and the range and ticks of a colour bar. No OpenGL.
#pragma once

#include <string>
#include <vector>

namespace sg::render {

struct Rgb {
  float r = 0, g = 0, b = 0;  // linear 0…1 (the maps are defined in display sRGB; we use the values as given)
};

enum class ColourMap { Viridis, Turbo };

// "viridis" or "turbo"; throws std::invalid_argument naming `what` (a flag or key) and the allowed values.
ColourMap parse_colour_map(const std::string& name, const std::string& what);
const char* colour_map_name(ColourMap m);

// Colour at t in [0, 1] (clamped; NaN gives the t = 0 colour), linear between 129 samples of the
// published 256-entry tables (viridis: van der Walt & Smith; turbo: Mikhailov), within 0.001 of them.
Rgb sample_colour_map(ColourMap m, double t);

// `n` ≥ 2 equally spaced colours from t = 0 to t = 1, as RGBA8 (alpha 255): the renderer's lookup texture.
std::vector<unsigned char> colour_map_rgba8(ColourMap m, int n);

// The colour bar's range: fixed, or auto (0 … a "nice" bound ≥ the largest value).
struct ColourRange {
  double min = 0, max = 1;  // value units (speed: m/s)
};

// 0 … nice_ceiling(max_value); max_value ≤ 0 or non-finite gives 0 … 1.
ColourRange auto_range(double max_value);
// The smallest 1, 2, 2.5 or 5 × 10^k that is ≥ x (x > 0).
double nice_ceiling(double x);

// Tick values inside [range.min, range.max]: about `target` ticks at a step of 1, 2 or 5 × 10^k,
// including both ends when they fall on the step.
std::vector<double> colour_bar_ticks(const ColourRange& range, int target = 5);
// A tick label with just enough decimals for the step ("0", "0.25", "1.5").
std::string tick_label(double value, double step);

}  // namespace sg::render
