#include "render/inset_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "render/frame_annotations.h"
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
  // The legend names what the inset draws: the region, the semicircle, and each arch with a part inside.
  std::vector<std::string> legend{printf_label("outlet region, x%.1f", magnification)};
  std::vector<Rgba8> colours{edge};
  const auto draw = [&](const Polyline& line, double width, Rgba8 colour) {
    const std::vector<std::vector<PixelPoint>> parts = clip_polyline(project(line), rect);
    for (const auto& part : parts) append_thick_polyline(part, width, false, colour, rs.overlay_triangles);
    return !parts.empty();
  };
  Polyline semicircle;
  for (int k = 0; k <= 32; ++k) {
    const double a = 3.14159265358979 * k / 32;
    semicircle.points.push_back({0.5 * d0 * std::cos(a), z0 + 0.5 * d0 * std::sin(a)});
  }
  const Rgba8 grey = arch_colour("semicircle");
  draw(semicircle, 1.5, grey);
  legend.push_back("semicircle  h = 0.50 D0"), colours.push_back(grey);
  for (const auto& [definition, arch] : f.arches) {
    if (arch.points.size() < 2) continue;
    Polyline line = arch;
    if (line.closed) line.points.push_back(line.points.front());
    const Rgba8 colour = arch_colour(definition);
    if (!draw(line, 2.5, colour)) continue;
    double top = arch.points[0].z;
    for (const auto& p : arch.points) top = std::max(top, p.z);
    legend.push_back(definition + "  h = " + tick_label((top - z0) / d0, 0.01) + " D0"), colours.push_back(colour);
  }
  const double small = 0.8 * font;
  add_text_block(rect.x, rect.y, small, 1.25 * small, legend, colours, rs);
}

}  // namespace sg::render
