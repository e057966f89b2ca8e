#include "core/scene/checkpoint_cadence.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sg {

std::optional<CheckpointCadence> parse_checkpoint_cadence(const std::string& text, std::string& why) {
  why = "give simulated seconds (0.05), a wall-clock time (\"90 s\", \"5 min\", \"2 h\") or \"off\"";
  if (text == "off") return CheckpointCadence{0, 0};
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value) || !(value >= 0)) return std::nullopt;
  std::string unit(end);
  while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
  if (unit.empty()) return CheckpointCadence{value, 0};  // 0: off
  double scale = 0;
  if (unit == "s" || unit == "s wall") scale = 1;
  else if (unit == "min" || unit == "min wall") scale = 60;
  else if (unit == "h" || unit == "h wall") scale = 3600;
  if (scale == 0) return std::nullopt;
  return CheckpointCadence{0, value * scale};  // 0 min: off
}

std::string describe(const CheckpointCadence& c) {
  char b[96];
  if (c.simulated > 0) std::snprintf(b, sizeof b, "every %.4g s simulated", c.simulated);
  else if (c.wall > 0 && std::fmod(c.wall, 60.0) == 0) std::snprintf(b, sizeof b, "every %.4g min wall", c.wall / 60);
  else if (c.wall > 0) std::snprintf(b, sizeof b, "every %.4g s wall", c.wall);
  else std::snprintf(b, sizeof b, "only when interrupted");
  return b;
}

}  // namespace sg
