#include "render/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace sg::render {

glm::dvec3 Camera::to_pixel(const glm::dvec3& world) const {
  const glm::dvec4 clip = projection * view * glm::dvec4(world, 1.0);
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  return {(ndc.x + 1) * 0.5 * width, (1 - ndc.y) * 0.5 * height, ndc.z};
}

namespace {

// Maps NDC of a projection that fills the whole image onto `area`: scale, then shift to its centre.
glm::dmat4 into_area(int width, int height, const PixelRect& area) {
  const double sx = area.width / width, sy = area.height / height;
  const double cx = (area.x + 0.5 * area.width) / width * 2 - 1;
  const double cy = 1 - (area.y + 0.5 * area.height) / height * 2;
  glm::dmat4 m(1.0);
  m[0][0] = sx, m[1][1] = sy, m[3][0] = cx, m[3][1] = cy;
  return m;
}

}  // namespace

Camera front_view_camera(const Bounds3& box, int width, int height, const PixelRect& area, double margin) {
  Camera cam;
  cam.orthographic = true;
  cam.width = width, cam.height = height;
  const glm::dvec3 c = box.centre(), s = glm::max(box.size(), glm::dvec3(1e-9));
  // Eye in front of the box (−y side), looking along +y, z up: eye x = scene x, eye y = scene z.
  const double depth = s.y;
  const glm::dvec3 eye(c.x, box.lo.y - depth - 1e-3, c.z);
  cam.view = glm::lookAt(eye, eye + glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  // Half extents in metres that fit the area's aspect.
  const double aspect = area.width / std::max(area.height, 1.0);
  double half_w = 0.5 * s.x * (1 + 2 * margin), half_h = 0.5 * s.z * (1 + 2 * margin);
  if (half_w / half_h < aspect) half_w = half_h * aspect;
  else half_h = half_w / aspect;
  cam.projection = into_area(width, height, area) * glm::ortho(-half_w, half_w, -half_h, half_h, 0.0, 3 * depth + 2e-3);
  return cam;
}

Camera orbit_camera(const Bounds3& box, int width, int height, const PixelRect& area, double azimuth_deg,
                    double elevation_deg, double fov_deg, double margin) {
  Camera cam;
  cam.orthographic = false;
  cam.width = width, cam.height = height;
  const double az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
  const double fov = glm::radians(std::clamp(fov_deg, 5.0, 120.0));
  const double aspect = area.width / std::max(area.height, 1.0);
  const double radius = 0.5 * glm::length(box.size()) * (1 + 2 * margin);
  // The narrower of the two fields of view must hold the bounding sphere.
  const double half_fov = std::min(0.5 * fov, std::atan(std::tan(0.5 * fov) * aspect));
  const double distance = radius / std::sin(half_fov);
  const glm::dvec3 towards_eye(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  const glm::dvec3 c = box.centre();
  const glm::dvec3 up = std::fabs(std::sin(el)) > 0.999 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  cam.view = glm::lookAt(c + distance * towards_eye, c, up);
  cam.projection = into_area(width, height, area) *
                   glm::perspective(fov, aspect, std::max(distance - radius, 1e-4), distance + radius);
  return cam;
}

}  // namespace sg::render
