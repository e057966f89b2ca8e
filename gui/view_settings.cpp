#include "gui/view_settings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sg::gui {

void ViewSettings::reset_camera() {
  const ViewSettings defaults;
  zoom = defaults.zoom, pan_x = defaults.pan_x, pan_y = defaults.pan_y;
  azimuth = defaults.azimuth, elevation = defaults.elevation;
}

void ViewSettings::drag(double dx, double dy, bool orbiting) {
  if (!orbiting) {
    pan_x += dx, pan_y += dy;
    return;
  }
  constexpr double kDegreesPerPixel = 0.4;
  azimuth = std::fmod(azimuth - kDegreesPerPixel * dx, 360.0);
  elevation = std::clamp(elevation + kDegreesPerPixel * dy, -89.0, 89.0);
}

void ViewSettings::scroll(double clicks, double x, double y, int width, int height) {
  const double next = std::clamp(zoom * std::pow(1.15, clicks), 0.05, 100.0);
  // Pixel p of a point q (unzoomed) is c + pan + zoom (q − c): keep p fixed as zoom changes.
  const double cx = 0.5 * width, cy = 0.5 * height;
  pan_x = x - cx - next * (x - cx - pan_x) / zoom;
  pan_y = y - cy - next * (y - cy - pan_y) / zoom;
  zoom = next;
}

std::string ViewSettings::speed_range_problem() const {
  if (auto_speed_range || speed_max > speed_min) return "";
  return "max speed must be above min speed: the automatic range is drawn until it is";
}

render::ViewOptions ViewSettings::view_options(int width, int height, bool three_dimensional) const {
  render::ViewOptions v;
  v.width = width, v.height = height;
  v.colour_map = colour_map;
  if (!auto_speed_range && speed_range_problem().empty()) v.speed_range = render::ColourRange{speed_min, speed_max};
  v.highlight_free_fall = free_fall;
  v.colour_bar = colour_bar;
  v.camera = (orbit || three_dimensional) ? render::ViewOptions::CameraKind::Orbit
                                          : render::ViewOptions::CameraKind::Front;
  v.azimuth_deg = azimuth, v.elevation_deg = elevation;
  v.zoom = zoom, v.pan_x_px = pan_x, v.pan_y_px = pan_y;
  const auto problems = v.validate();
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  return v;
}

}  // namespace sg::gui
