#include "render/colour_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sg::render {

namespace {
#include "render/colour_map_tables.inc"

template <int N>
Rgb lerp_table(const float (&table)[N][3], double t) {
  if (!(t > 0)) t = 0;  // also NaN
  if (t > 1) t = 1;
  const double x = t * (N - 1);
  const int i = std::min(static_cast<int>(x), N - 2);
  const float f = static_cast<float>(x - i);
  const float* a = table[i];
  const float* b = table[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}
}  // namespace

ColourMap parse_colour_map(const std::string& name, const std::string& what) {
  if (name == "viridis") return ColourMap::Viridis;
  if (name == "turbo") return ColourMap::Turbo;
  throw std::invalid_argument(what + " = \"" + name + "\": unknown colour map; one of viridis, turbo");
}

const char* colour_map_name(ColourMap m) { return m == ColourMap::Viridis ? "viridis" : "turbo"; }

Rgb sample_colour_map(ColourMap m, double t) {
  return m == ColourMap::Viridis ? lerp_table(k_viridis, t) : lerp_table(k_turbo, t);
}

std::vector<unsigned char> colour_map_rgba8(ColourMap m, int n) {
  if (n < 2) throw std::invalid_argument("colour_map_rgba8: need at least 2 colours");
  std::vector<unsigned char> out(static_cast<std::size_t>(n) * 4);
  const auto byte = [](float v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  for (int i = 0; i < n; ++i) {
    const Rgb c = sample_colour_map(m, static_cast<double>(i) / (n - 1));
    out[4 * i] = byte(c.r), out[4 * i + 1] = byte(c.g), out[4 * i + 2] = byte(c.b), out[4 * i + 3] = 255;
  }
  return out;
}

double nice_ceiling(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * decade >= x * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

ColourRange auto_range(double max_value) {
  if (!(max_value > 0) || !std::isfinite(max_value)) return {0, 1};
  return {0, nice_ceiling(max_value)};
}

namespace {
double tick_step(const ColourRange& r, int target) {
  const double raw = (r.max - r.min) / std::max(target - 1, 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * decade >= raw * (1 - 1e-9)) return m * decade;
  return 10 * decade;
}
}  // namespace

std::vector<double> colour_bar_ticks(const ColourRange& r, int target) {
  if (!(r.max > r.min)) return {r.min};
  const double step = tick_step(r, target);
  std::vector<double> ticks;
  for (double k = std::ceil(r.min / step - 1e-9); k * step <= r.max + 1e-9 * step; k += 1) ticks.push_back(k * step);
  return ticks;
}

std::string tick_label(double value, double step) {
  int decimals = 0;
  while (decimals < 6 && std::fabs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6)
    ++decimals;
  if (std::fabs(value) < 0.5 * step * 1e-6) value = 0;  // no "-0"
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

}  // namespace sg::render
