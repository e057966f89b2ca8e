#include "gui/grain_picking.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <glm/glm.hpp>

#include "render/overlay_geometry.h"
#include "core/physics/sphere.h"

namespace sg::gui {

std::optional<std::size_t> pick_grain(const render::Camera& camera, double x, double y, const ParticleView& g) {
  if (g.space != MemorySpace::Host) throw std::invalid_argument("pick_grain needs a host view");
  // The ray through the pixel: unproject its NDC point at the near and far planes.
  const glm::dmat4 inverse = glm::inverse(camera.projection * camera.view);
  const double nx = 2.0 * x / camera.width - 1.0, ny = 1.0 - 2.0 * y / camera.height;
  const auto unproject = [&](double z) {
    const glm::dvec4 p = inverse * glm::dvec4(nx, ny, z, 1.0);
    return glm::dvec3(p) / p.w;
  };
  const glm::dvec3 origin = unproject(-1.0);
  const glm::dvec3 dir = glm::normalize(unproject(1.0) - origin);

  std::optional<std::size_t> best;
  double best_t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.count; ++i) {
    // |origin + t dir − c|² = r²: t = b ∓ √(b² − (|oc|² − r²)), b = dir·(c − origin).
    const glm::dvec3 oc = glm::dvec3(g.x[i], g.y[i], g.z[i]) - origin;
    const double b = glm::dot(oc, dir);
    const double disc = b * b - (glm::dot(oc, oc) - g.radius[i] * g.radius[i]);
    if (disc < 0) continue;
    const double t = b - std::sqrt(disc);
    if (t >= 0 && t < best_t) best_t = t, best = i;
  }
  return best;
}

GrainReport grain_report(const ParticleView& g, std::size_t i) {
  GrainReport r;
  r.id = g.id[i];
  r.position = {g.x[i], g.y[i], g.z[i]};
  r.velocity = {g.vx[i], g.vy[i], g.vz[i]};
  r.angular_velocity = {g.wx[i], g.wy[i], g.wz[i]};
  r.acceleration = {g.fx[i] / g.mass[i], g.fy[i] / g.mass[i], g.fz[i] / g.mass[i]};
  r.radius = g.radius[i];
  r.contacts = g.contacts ? g.contacts[i] : 0;
  for (std::size_t j = 0; j < g.count; ++j) {
    if (j == i) continue;
    const double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i], dz = g.z[j] - g.z[i];
    const double reach = g.radius[i] + g.radius[j];
    if (dx * dx + dy * dy + dz * dz < reach * reach) {
      r.partner_ids.push_back(g.id[j]);
      r.partner_index.push_back(j);
    }
  }
  return r;
}

std::string report_line(const GrainReport& r) {
  char buf[512];
  const auto v3 = [](const Vec3d& v) {
    char s[96];
    std::snprintf(s, sizeof s, "%.9g %.9g %.9g", v.x, v.y, v.z);
    return std::string(s);
  };
  std::snprintf(buf, sizeof buf,
                "picked grain %d position %s m velocity %s m/s angular_velocity %s rad/s acceleration %s m/s^2 "
                "contacts %d partners ",
                r.id, v3(r.position).c_str(), v3(r.velocity).c_str(), v3(r.angular_velocity).c_str(),
                v3(r.acceleration).c_str(), r.contacts);
  std::string line = buf;
  for (std::size_t k = 0; k < r.partner_ids.size(); ++k) line += (k ? "," : "") + std::to_string(r.partner_ids[k]);
  if (r.partner_ids.empty()) line += "none";
  return line;
}

void append_grain_ring(const render::Camera& camera, const Vec3d& centre, double radius, double width_px,
                       render::Rgba8 colour, std::vector<render::OverlayVertex>& out) {
  // The outline's radius in px: the centre and a point one radius along the camera's right axis.
  const glm::dvec3 right = glm::normalize(glm::dvec3(glm::inverse(camera.view)[0]));
  const glm::dvec3 c = camera.to_pixel(centre), edge = camera.to_pixel(centre + radius * right);
  const double r = glm::length(glm::dvec2(edge - c)) + 0.5 * width_px + 1.0;
  constexpr int kSegments = 24;
  std::vector<render::PixelPoint> ring;
  for (int k = 0; k < kSegments; ++k) {
    const double a = 2.0 * kPi * k / kSegments;
    ring.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  render::append_thick_polyline(ring, width_px, true, colour, out);
}

}  // namespace sg::gui
