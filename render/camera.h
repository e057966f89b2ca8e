// Cameras that frame a scene's bounds in a rectangle of the image: an orthographic front view (looking
// along +y, x to the right, z up) for quasi-2D hoppers and an orbit camera (perspective) for 3D silos.
// Plain matrices, no OpenGL: the GL renderer uploads them, tests check where points land.
#pragma once

#include <glm/glm.hpp>

namespace sg::render {

// Axis-aligned box in the scene frame, m.
struct Bounds3 {
  glm::dvec3 lo{0.0}, hi{0.0};
  glm::dvec3 centre() const { return 0.5 * (lo + hi); }
  glm::dvec3 size() const { return hi - lo; }
};

// A rectangle of the image in pixels, origin at the top-left corner, y down.
struct PixelRect {
  double x = 0, y = 0, width = 0, height = 0;
};

struct Camera {
  bool orthographic = true;
  int width = 0, height = 0;   // image, px
  glm::dmat4 view{1.0};        // scene frame → eye space (eye at the origin looking along −z)
  glm::dmat4 projection{1.0};  // eye space → clip space (OpenGL conventions, depth −1…1)

  // Pixel position (x right, y down, origin top-left, pixel centres at +0.5) and NDC depth of a point.
  glm::dvec3 to_pixel(const glm::dvec3& world) const;
};

// Front view: the box's x–z extent fills `area` (keeping aspect, `margin` = fraction of the extent
// left free around it); depth covers the box's y extent.
Camera front_view_camera(const Bounds3& box, int width, int height, const PixelRect& area, double margin = 0.04);

// Orbit camera around the box centre: azimuth about z from the front view (0° looks along +y),
// elevation above the x–y plane, vertical field of view; the box's bounding sphere fills `area`.
Camera orbit_camera(const Bounds3& box, int width, int height, const PixelRect& area, double azimuth_deg,
                    double elevation_deg, double fov_deg, double margin = 0.04);

}  // namespace sg::render
