// The view panel's state (colouring, overlays, camera) and the mouse gestures that change the camera,
// turned into the renderer's ViewOptions. No OpenGL here.
#pragma once

#include <string>

#include "gui/frame_overlays.h"
#include "render/scene_builder.h"

namespace sg::gui {

// The panels' scale (font and widths) for a window `height` px high: 1 up to 1000 px, then with the
// height (a 4K window gets twice the font and panel), at most 3.
inline double ui_scale(int height) { return height <= 1000 ? 1.0 : (height > 3000 ? 3.0 : height / 1000.0); }

struct ViewSettings {
  // Colouring (defaults: viridis over an automatic range, free-fall grains highlighted at the scene's ε).
  render::ColourMap colour_map = render::ColourMap::Viridis;
  bool auto_speed_range = true;
  double speed_min = 0, speed_max = 1;  // m/s, with auto_speed_range off
  bool free_fall = true;
  double free_fall_epsilon = 0.1;  // |a − g| < ε|g|; the GUI starts from the scene's statistics.epsilon
  bool colour_bar = true;
  FrameOverlays overlays;  // arch (definition, λ), heat map (field)

  // Camera: zoom and pan (px) of the framed view; orbit angles (3D scenes, or `orbit` on), degrees.
  bool orbit = false;  // false: front view for quasi-2D scenes (auto)
  double zoom = 1, pan_x = 0, pan_y = 0;
  double azimuth = 30, elevation = 20;

  void reset_camera();
  // A drag by (dx, dy) px: pans the front view, turns the orbit camera (0.4°/px, elevation −89 … 89°).
  void drag(double dx, double dy, bool orbiting);
  // `clicks` of the wheel at pixel (x, y) of a width × height view: zooms by 1.15 per click about that
  // point (it stays under the cursor), within 0.05 … 100.
  void scroll(double clicks, double x, double y, int width, int height);

  // Empty, or what is wrong with the typed speed range (the panel shows it under the fields).
  std::string speed_range_problem() const;
  // The renderer's options for a width × height view. A typed speed range that is not a range (see
  // speed_range_problem()) draws the automatic one meanwhile; auto_speed_range stays as the user set it.
  render::ViewOptions view_options(int width, int height, bool three_dimensional) const;
};

}  // namespace sg::gui
