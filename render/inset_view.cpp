#include "render/inset_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "render/overlay_geometry.h"

namespace sg::render {

namespace {
std::string printf_label(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
}  // namespace

PixelRect inset_rect(const SceneGeometry& g, const ViewOptions& o, PixelRect& area) {
  const double font = overlay_font(o), pad = 0.5 * font;
  const glm::dvec3 s = g.bounds.size();
  const double needed = area.height / 1.08 * s.x / std::max(s.z, 1e-12);  // the front view's width, px
  const double free = area.width - needed;
  if (!g.three_dimensional && free >= area.width / 3) {
    area.width = needed * 1.04;
    const double w = free * 0.96 - 2 * pad, h = std::min(0.5 * w, area.height - 2 * pad);
    return {area.x + area.width + pad, area.y + 0.5 * (area.height - h), 2 * h, h};
  }
  const double w = std::min(area.width - 2 * pad, 2 * (0.5 * area.height - pad));
  return {area.x + area.width - w - pad, area.y + pad, w, 0.5 * w};
}

void add_inset(const SceneGeometry& g, const ViewOptions& o, const PixelRect& rect, const FrameInfo& f,
               RenderScene& rs) {
  const double d0 = g.outlet_width, z0 = g.outlet_z, font = overlay_font(o);
  Bounds3 box = g.bounds;
  box.lo.x = -3 * d0, box.hi.x = 3 * d0, box.lo.z = z0 - 0.5 * d0, box.hi.z = z0 + 2.5 * d0;
  const Camera c = front_view_camera(box, o.width, o.height, rect, 0.0);
  rs.insets.push_back({c, rect});
  const Rgba8 edge{235, 235, 240, 255};
  append_rect({rect.x - 2, rect.y - 2, rect.width + 4, 2}, edge, rs.overlay_triangles);
  append_rect({rect.x - 2, rect.y + rect.height, rect.width + 4, 2}, edge, rs.overlay_triangles);
  append_rect({rect.x - 2, rect.y, 2, rect.height}, edge, rs.overlay_triangles);
  append_rect({rect.x + rect.width, rect.y, 2, rect.height}, edge, rs.overlay_triangles);
  const double y = g.bounds.centre().y;
  const auto project = [&](const Polyline& line) {
    std::vector<PixelPoint> px;
    for (const auto& p : line.points) {
      const glm::dvec3 q = c.to_pixel({p.x, y, p.z});
      px.push_back({q.x, q.y});
    }
    return px;
  };
  const double magnification = (c.to_pixel({d0, y, z0}).x - c.to_pixel({0, y, z0}).x) /
                               std::max(rs.camera.to_pixel({d0, y, z0}).x - rs.camera.to_pixel({0, y, z0}).x, 1e-9);
  std::vector<std::pair<std::string, Rgba8>> legend{{printf_label("outlet region, x%.1f", magnification), edge}};
  Polyline semicircle;
  for (int k = 0; k <= 32; ++k) {
    const double a = 3.14159265358979 * k / 32;
    semicircle.points.push_back({0.5 * d0 * std::cos(a), z0 + 0.5 * d0 * std::sin(a)});
  }
  append_thick_polyline(project(semicircle), 1.5, false, {160, 160, 170, 255}, rs.overlay_triangles);
  legend.push_back({"semicircle  h = 0.50 D0", {160, 160, 170, 255}});
  const Rgba8 colours[3] = {{255, 255, 255, 255}, {90, 220, 255, 255}, {255, 170, 60, 255}};
  for (std::size_t k = 0; k < f.arches.size(); ++k) {
    const Polyline& a = f.arches[k].second;
    if (a.points.size() < 2) continue;
    const Rgba8 colour = colours[k % 3];
    append_thick_polyline(project(a), 2.5, a.closed, colour, rs.overlay_triangles);
    double top = a.points[0].z;
    for (const auto& p : a.points) top = std::max(top, p.z);
    legend.push_back({f.arches[k].first + "  h = " + tick_label((top - z0) / d0, 0.01) + " D0", colour});
  }
  const float small = float(0.8 * font);
  append_rect({rect.x, rect.y, 0.5 * small * 24, 1.25 * small * legend.size() + 0.4 * small}, {0, 0, 0, 150},
              rs.overlay_triangles);
  for (std::size_t k = 0; k < legend.size(); ++k)
    rs.labels.push_back({TextLabel::Anchor::Left, float(rect.x + 0.4 * small),
                         float(rect.y + 0.2 * small + 1.25 * small * k), small, legend[k].second, legend[k].first});
}

}  // namespace sg::render
