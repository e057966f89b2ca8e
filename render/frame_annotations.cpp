#include "render/frame_annotations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/overlay_geometry.h"
#include "render/text_metrics.h"

namespace sg::render {

const Rgba8 kTextColour{235, 235, 240, 255};

Rgba8 arch_colour(const std::string& definition) {
  if (definition == "free-fall") return {255, 255, 255, 255};
  if (definition == "contact-number") return {90, 220, 255, 255};
  if (definition == "velocity") return {255, 170, 60, 255};
  return {160, 160, 170, 255};
}

namespace {
double hud_font(const ViewOptions& o) { return 1.05 * overlay_font(o); }

// The panel of add_text_block, px.
PixelRect text_block_rect(double x, double y, double size, double line, const std::vector<std::string>& lines) {
  double widest = 0;
  for (const std::string& l : lines) widest = std::max(widest, text_width(l, size));
  const double pad = 0.5 * size;
  return {x, y, widest + 2 * pad, 2 * pad + line * double(lines.size())};
}
}  // namespace

void add_text_block(double x, double y, double size, double line, const std::vector<std::string>& lines,
                    const std::vector<Rgba8>& colours, RenderScene& rs) {
  rs.panels.push_back({text_block_rect(x, y, size, line, lines)});
  const double pad = 0.5 * size;
  for (std::size_t k = 0; k < lines.size(); ++k)
    rs.labels.push_back({TextLabel::Anchor::Left, float(x + pad), float(y + pad + line * double(k)), float(size),
                         k < colours.size() ? colours[k] : kTextColour, lines[k]});
}

std::vector<std::string> hud_lines(const SceneGeometry& g, const FrameInfo& f) {
  std::vector<std::string> lines{g.name};
  char buf[96];
  std::snprintf(buf, sizeof buf, "t = %.3f s", f.time);
  lines.push_back(buf);
  if (f.grains_in_hopper) {
    std::snprintf(buf, sizeof buf, "grains in hopper %lld", *f.grains_in_hopper);
    lines.push_back(buf);
  }
  if (f.flow_rate) {
    std::snprintf(buf, sizeof buf, "flow rate %.4f kg/s", *f.flow_rate);
    lines.push_back(buf);
  }
  if (!f.arch && !f.arch_note.empty()) lines.push_back(f.arch_note);  // why there is no arch
  return lines;
}

PixelRect hud_rect(const ViewOptions& o, const std::vector<std::string>& lines) {
  const double font = hud_font(o);
  return text_block_rect(0.5 * font, 0.5 * font, font, 1.25 * font, lines);
}

PixelRect hud_layout_rect(const ViewOptions& o, const SceneGeometry& g, const FrameInfo& f) {
  FrameInfo widest;
  widest.time = 88.888, widest.grains_in_hopper = 8888888, widest.flow_rate = 8.8888;
  widest.arch_note = f.arch_definition + " arch: none yet (88888 samples)";
  const PixelRect all = hud_rect(o, hud_lines(g, widest)), now = hud_rect(o, hud_lines(g, f));
  return {all.x, all.y, std::max(all.width, now.width), std::max(all.height, now.height)};
}

void add_hud(const ViewOptions& o, const std::vector<std::string>& lines, RenderScene& rs) {
  const double font = hud_font(o);
  add_text_block(0.5 * font, 0.5 * font, font, 1.25 * font, lines, {}, rs);
}

void add_colour_bar(const ViewOptions& o, const GrainStyle& style, bool over, RenderScene& rs) {
  const PixelRect bar = colour_bar_rect(o);
  const float font = float(overlay_font(o));
  append_colour_bar(bar, style.colour_map, 64, rs.overlay_triangles);
  const double cap = over ? 0.9 * font : 0.0;  // px
  if (over) {                                  // a triangle on top of the bar says so, as matplotlib's "extend" does
    const Rgba8 top = to_rgba8(sample_colour_map(style.colour_map, 1.0f));
    rs.overlay_triangles.push_back({float(bar.x), float(bar.y), top});
    rs.overlay_triangles.push_back({float(bar.x + bar.width), float(bar.y), top});
    rs.overlay_triangles.push_back({float(bar.x + 0.5 * bar.width), float(bar.y - cap), top});
  }
  const auto label = [&](double x, double y, const std::string& text) {
    rs.labels.push_back({TextLabel::Anchor::Left, float(x), float(y), font, kTextColour, text});
  };
  label(bar.x, bar.y - cap - 2.6 * font, "speed");
  label(bar.x, bar.y - cap - 1.4 * font, "m/s");
  const ColourRange r = style.speed_range;
  const std::vector<double> ticks = colour_bar_ticks(r, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  const double tick_len = 0.4 * bar.width;
  for (double v : ticks) {
    const double y = bar.y + bar.height * (1 - (v - r.min) / (r.max - r.min));
    append_rect({bar.x + bar.width, y - 1, tick_len, 2}, kTextColour, rs.overlay_triangles);
    label(bar.x + bar.width + 1.5 * tick_len, y - 0.5 * font, tick_label(v, step));
  }
  if (style.highlight_free_fall) {
    const double y = bar.y + bar.height + 1.5 * font;
    append_rect({bar.x, y, bar.width, font}, to_rgba8(style.highlight), rs.overlay_triangles);
    char text[64];
    std::snprintf(text, sizeof text, "ε = %g", style.free_fall_epsilon);
    label(bar.x + bar.width + 0.5 * tick_len, y, "free fall");
    label(bar.x + bar.width + 0.5 * tick_len, y + 1.2 * font, text);
  }
}

double heat_bar_room(const ViewOptions& o) { return 3.4 * overlay_font(o); }

void add_heat_bar(const ViewOptions& o, const PixelRect& area, const FrameInfo& f, RenderScene& rs) {
  const double font = overlay_font(o);  // the ticks too: smaller text at the smallest font is unreadable
  const PixelRect bar{area.x + 0.15 * area.width, o.height - 2.0 * font, 0.7 * area.width, 0.6 * font};
  append_horizontal_colour_bar(bar, ColourMap::Turbo, 64, rs.overlay_triangles);
  rs.labels.push_back({TextLabel::Anchor::Left, float(bar.x), float(bar.y - 1.15 * font), float(font), kTextColour,
                       f.heat_map_title});
  const ColourRange r = f.heat_map_range;
  const double step = 0.5 * (r.max - r.min);
  for (int k = 0; k < 3; ++k) {
    const double v = r.min + k * step;
    const double x = bar.x + bar.width * k / 2.0;
    append_rect({x - 1, bar.y + bar.height, 2, 0.25 * font}, kTextColour, rs.overlay_triangles);
    rs.labels.push_back({TextLabel::Anchor::Centre, float(x), float(bar.y + bar.height + 0.3 * font), float(font),
                         kTextColour, tick_label(v, std::abs(step) > 0 ? std::abs(step) / 5 : 0.1)});
  }
}

void add_arch(const SceneGeometry& g, const ViewOptions& o, const FrameInfo& f, double y, RenderScene& rs) {
  if (!f.arch || f.arch->points.size() < 2) return;
  std::vector<PixelPoint> px;
  for (const auto& p : f.arch->points) {
    const glm::dvec3 q = rs.camera.to_pixel({p.x, y, p.z});
    px.push_back({q.x, q.y});
  }
  const Rgba8 colour = arch_colour(f.arch_definition);
  const double width = o.contour_width_px > 0 ? o.contour_width_px : std::max(2.0, o.height / 240.0);
  append_thick_polyline(px, width, f.arch->closed, colour, rs.overlay_triangles);
  // Its label above the apex: the name and h/D0 (the apex's height above the outlet), on a backing so
  // that it reads over the grains.
  std::size_t apex = 0;
  for (std::size_t k = 1; k < f.arch->points.size(); ++k)
    if (f.arch->points[k].z > f.arch->points[apex].z) apex = k;
  std::string label = f.arch_definition + " arch";
  if (g.outlet_width > 0) label += " h = " + tick_label(f.arch->points[apex].z / g.outlet_width, 0.01) + " D0";
  const double font = overlay_font(o), w = text_width(label, font), pad = 0.3 * font;
  const double lx = px[apex].x, ly = px[apex].y - 1.6 * font;
  rs.panels.push_back({{lx - 0.5 * w - pad, ly - 0.15 * font, w + 2 * pad, 1.3 * font}, {0, 0, 0, 140}});
  rs.labels.push_back({TextLabel::Anchor::Centre, float(lx), float(ly), float(font), colour, label});
}

}  // namespace sg::render
