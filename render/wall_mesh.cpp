#include "render/wall_mesh.h"

#include <cmath>

#include "core/physics/sphere.h"

namespace sg::render {

namespace {

void append_vertex(const glm::dvec3& p, const glm::dvec3& n, Rgba8 c, std::vector<MeshVertex>& out) {
  out.push_back({float(p.x), float(p.y), float(p.z), float(n.x), float(n.y), float(n.z), c});
}

// Quad p, p + a, p + a + b, p + b with normal n, as two triangles.
void append_quad(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& n, Rgba8 c,
                 std::vector<MeshVertex>& out) {
  for (const glm::dvec3& q : {p, p + a, p + a + b, p, p + a + b, p + b}) append_vertex(q, n, c, out);
}

// Two in-plane unit axes perpendicular to n.
void plane_axes(const glm::dvec3& n, glm::dvec3& u, glm::dvec3& v) {
  const glm::dvec3 helper = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  u = glm::normalize(glm::cross(n, helper));
  v = glm::cross(n, u);
}

// Half extent of the box along unit direction d.
double half_extent_along(const Bounds3& b, const glm::dvec3& d) {
  const glm::dvec3 h = 0.5 * b.size();
  return std::fabs(d.x) * h.x + std::fabs(d.y) * h.y + std::fabs(d.z) * h.z;
}

// A plate of the rectangle's frame from u = u0 to u1 (all of v), as a slab behind the contact face.
void append_plate_strip(const Wall<double>& w, double u0, double u1, double thickness, Rgba8 c,
                        std::vector<MeshVertex>& out) {
  const glm::dvec3 corner = w.origin + u0 * w.axis_u - w.half_v * w.axis_v - 0.5 * thickness * w.normal;
  append_box(corner, (u1 - u0) * w.axis_u, 2 * w.half_v * w.axis_v, thickness * w.normal, c, out);
}

// Annulus between radii r0 < r1 in the disc's plane, as a thin slab (top, bottom and the rims).
void append_annulus(const Wall<double>& w, double r0, double r1, double thickness, int segments, Rgba8 c,
                    std::vector<MeshVertex>& out) {
  glm::dvec3 u, v;
  plane_axes(w.normal, u, v);
  const glm::dvec3 up = 0.5 * thickness * w.normal;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    const glm::dvec3 d0 = std::cos(a0) * u + std::sin(a0) * v, d1 = std::cos(a1) * u + std::sin(a1) * v;
    const glm::dvec3 in0 = w.origin + r0 * d0, in1 = w.origin + r0 * d1;
    const glm::dvec3 out0 = w.origin + r1 * d0, out1 = w.origin + r1 * d1;
    for (const double s : {1.0, -1.0}) {  // top and bottom faces
      const glm::dvec3 off = s * up;
      for (const glm::dvec3& q : {in0 + off, out0 + off, out1 + off, in0 + off, out1 + off, in1 + off})
        append_vertex(q, s * w.normal, c, out);
    }
    append_quad(out0 - up, out1 - out0, 2.0 * up, d0, c, out);  // outer rim
    if (r0 > 0) append_quad(in0 - up, in1 - in0, 2.0 * up, -d0, c, out);
  }
}

}  // namespace

void append_box(const glm::dvec3& corner, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, Rgba8 colour,
                std::vector<MeshVertex>& out) {
  const glm::dvec3 na = glm::normalize(a), nb = glm::normalize(b), nc = glm::normalize(c);
  append_quad(corner, a, b, -nc, colour, out);
  append_quad(corner + c, a, b, nc, colour, out);
  append_quad(corner, a, c, -nb, colour, out);
  append_quad(corner + b, a, c, nb, colour, out);
  append_quad(corner, b, c, -na, colour, out);
  append_quad(corner + a, b, c, na, colour, out);
}

void append_wall_mesh(const Wall<double>& w, const Bounds3& bounds, const glm::dvec3& to_camera, const WallStyle& style,
                      std::vector<MeshVertex>& out) {
  const double t = style.thickness > 0 ? style.thickness : 0.01 * glm::length(bounds.size());
  const glm::dvec3 n = w.normal;
  switch (w.kind) {
    case WallKind::Plane: {
      const double facing = glm::dot(n, to_camera);
      if (facing < -0.5) return;  // between the camera and the grains
      glm::dvec3 u, v;
      plane_axes(n, u, v);
      const glm::dvec3 centre = bounds.centre() - glm::dot(bounds.centre() - w.origin, n) * n;
      const double hu = half_extent_along(bounds, u), hv = half_extent_along(bounds, v);
      const Rgba8 colour = facing > 0.5 ? style.panel : style.wall;
      // A slab outside the domain (behind the contact face), so that an edge-on wall shows its thickness.
      append_box(centre - hu * u - hv * v - t * n, 2 * hu * u, 2 * hv * v, t * n, colour, out);
      return;
    }
    case WallKind::Rectangle: {
      const double s = w.slot_half_width;
      if (s <= 0) {
        append_plate_strip(w, -w.half_u, w.half_u, t, style.wall, out);
        return;
      }
      append_plate_strip(w, -w.half_u, -s, t, style.wall, out);
      append_plate_strip(w, s, w.half_u, t, style.wall, out);
      if (!w.slot_open) append_plate_strip(w, -s, s, 0.5 * t, style.gate, out);
      return;
    }
    case WallKind::Disc: {
      const double s = w.slot_half_width;
      append_annulus(w, s > 0 ? s : 0, w.half_u, t, style.segments, style.wall, out);
      if (s > 0 && !w.slot_open) append_annulus(w, 0, s, 0.5 * t, style.segments, style.gate, out);
      return;
    }
    case WallKind::Cylinder: {
      glm::dvec3 u, v;
      plane_axes(n, u, v);
      const double centre = glm::dot(bounds.centre() - w.origin, n), half = half_extent_along(bounds, n);
      const glm::dvec3 base = w.origin + (centre - half) * n, along = 2 * half * n;
      for (int i = 0; i < style.segments; ++i) {
        const double a0 = 2 * kPi * i / style.segments, a1 = 2 * kPi * (i + 1) / style.segments;
        const glm::dvec3 d0 = std::cos(a0) * u + std::sin(a0) * v, d1 = std::cos(a1) * u + std::sin(a1) * v;
        const glm::dvec3 inward = -glm::normalize(d0 + d1);
        if (glm::dot(inward, to_camera) < -0.05) continue;  // the near half hides the grains
        append_quad(base + w.half_u * d0, w.half_u * (d1 - d0), along, inward, style.panel, out);
      }
      return;
    }
  }
}

}  // namespace sg::render
