#include "render/overlay_geometry.h"

#include <algorithm>
#include <cmath>

namespace sg::render {

namespace {
void append_tri(const PixelPoint& a, const PixelPoint& b, const PixelPoint& c, Rgba8 ca, Rgba8 cb, Rgba8 cc,
                std::vector<OverlayVertex>& out) {
  out.push_back({float(a.x), float(a.y), ca});
  out.push_back({float(b.x), float(b.y), cb});
  out.push_back({float(c.x), float(c.y), cc});
}
}  // namespace

void append_rect(const PixelRect& r, Rgba8 c, std::vector<OverlayVertex>& out) {
  const PixelPoint p0{r.x, r.y}, p1{r.x + r.width, r.y}, p2{r.x + r.width, r.y + r.height}, p3{r.x, r.y + r.height};
  append_tri(p0, p1, p2, c, c, c, out);
  append_tri(p0, p2, p3, c, c, c, out);
}

void append_colour_bar(const PixelRect& r, ColourMap map, int segments, std::vector<OverlayVertex>& out) {
  for (int i = 0; i < segments; ++i) {
    const double t0 = double(i) / segments, t1 = double(i + 1) / segments;
    const double y0 = r.y + r.height * (1 - t0), y1 = r.y + r.height * (1 - t1);  // t0 lower on screen
    const Rgba8 c0 = to_rgba8(sample_colour_map(map, t0)), c1 = to_rgba8(sample_colour_map(map, t1));
    const PixelPoint a{r.x, y0}, b{r.x + r.width, y0}, c{r.x + r.width, y1}, d{r.x, y1};
    append_tri(a, b, c, c0, c0, c1, out);
    append_tri(a, c, d, c0, c1, c1, out);
  }
}

void append_horizontal_colour_bar(const PixelRect& r, ColourMap map, int segments, std::vector<OverlayVertex>& out) {
  for (int i = 0; i < segments; ++i) {
    const double t0 = double(i) / segments, t1 = double(i + 1) / segments;
    const double x0 = r.x + r.width * t0, x1 = r.x + r.width * t1;
    const Rgba8 c0 = to_rgba8(sample_colour_map(map, t0)), c1 = to_rgba8(sample_colour_map(map, t1));
    const PixelPoint a{x0, r.y}, b{x1, r.y}, c{x1, r.y + r.height}, d{x0, r.y + r.height};
    append_tri(a, b, c, c0, c1, c1, out);
    append_tri(a, c, d, c0, c1, c0, out);
  }
}

void append_thick_polyline(const std::vector<PixelPoint>& pts, double width, bool closed, Rgba8 colour,
                           std::vector<OverlayVertex>& out) {
  const std::size_t n = pts.size();
  if (n < 2) return;
  const double half = 0.5 * width;
  // Unit normal of segment i (from point i to i + 1, wrapping when closed).
  const auto normal = [&](std::size_t i) {
    const PixelPoint& a = pts[i % n];
    const PixelPoint& b = pts[(i + 1) % n];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    return len > 0 ? PixelPoint{-dy / len, dx / len} : PixelPoint{0, 0};
  };
  const std::size_t segments = closed ? n : n - 1;
  // Offset of each point: the miter of its two segments (an end point: its segment's normal).
  std::vector<PixelPoint> offset(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_prev = closed || i > 0, has_next = closed || i + 1 < n;
    const PixelPoint np = has_prev ? normal((i + n - 1) % n) : normal(i);
    const PixelPoint nn = has_next ? normal(i) : np;
    PixelPoint m{np.x + nn.x, np.y + nn.y};
    const double len = std::hypot(m.x, m.y);
    if (len < 1e-9) m = nn;  // a full turn back: use the segment normal
    else m = {m.x / len, m.y / len};
    const double cosine = m.x * nn.x + m.y * nn.y;
    const double scale = std::min(half / std::max(cosine, 1e-6), 2 * width);
    offset[i] = {m.x * scale, m.y * scale};
  }
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t i = s, j = (s + 1) % n;
    const PixelPoint a{pts[i].x + offset[i].x, pts[i].y + offset[i].y},
        b{pts[i].x - offset[i].x, pts[i].y - offset[i].y};
    const PixelPoint c{pts[j].x - offset[j].x, pts[j].y - offset[j].y},
        d{pts[j].x + offset[j].x, pts[j].y + offset[j].y};
    append_tri(a, b, c, colour, colour, colour, out);
    append_tri(a, c, d, colour, colour, colour, out);
  }
}

std::vector<std::vector<PixelPoint>> clip_polyline(const std::vector<PixelPoint>& points, const PixelRect& r) {
  std::vector<std::vector<PixelPoint>> runs;
  bool open_run = false;  // the last run ends at the last segment's end, inside
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const PixelPoint a = points[k], b = points[k + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    double t0 = 0, t1 = 1;
    bool inside = true;
    // Each edge: p t ≤ q keeps the part of the segment on the rectangle's side.
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.x - r.x, r.x + r.width - a.x, a.y - r.y, r.y + r.height - a.y};
    for (int e = 0; e < 4 && inside; ++e) {
      if (p[e] == 0) {
        inside = q[e] >= 0;
      } else {
        const double t = q[e] / p[e];
        if (p[e] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        inside = t0 <= t1;
      }
    }
    if (!inside) {
      open_run = false;
      continue;
    }
    const PixelPoint from{a.x + t0 * dx, a.y + t0 * dy}, to{a.x + t1 * dx, a.y + t1 * dy};
    if (!open_run || t0 > 0) runs.push_back({from});
    runs.back().push_back(to);
    open_run = t1 >= 1;
  }
  return runs;
}

}  // namespace sg::render
