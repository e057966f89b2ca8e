#include "render/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/frame_annotations.h"
#include "render/inset_view.h"
#include "render/overlay_geometry.h"
#include "render/wall_mesh.h"

namespace sg::render {

Rgba8 to_rgba8(const Rgb& c, float alpha) {
  const auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {byte(c.r), byte(c.g), byte(c.b), byte(alpha)};
}

SceneGeometry scene_geometry(const Scene& scene, const GrainInstance* grains, std::size_t count) {
  SceneGeometry g;
  g.name = scene.name;
  g.walls = scene.walls;
  g.free_fall_epsilon = scene.statistics.epsilon;
  const double gravity = glm::length(glm::dvec3(scene.gravity.x, scene.gravity.y, scene.gravity.z));
  for (const ExplicitGrain& e : scene.grains) g.largest_radius = std::max(g.largest_radius, e.radius);
  for (std::size_t i = 0; i < count; ++i) g.largest_radius = std::max(g.largest_radius, double(grains[i].radius));
  if (scene.hopper) {
    const HopperSpec& h = *scene.hopper;
    g.largest_radius = std::max(g.largest_radius, 0.5 * h.sizes.largest());
    g.outlet_wall = scene.outlet_wall;
    g.outlet_width = h.outlet_width;
    if (scene.outlet_wall >= 0) g.outlet_z = scene.walls[scene.outlet_wall].origin.z;
    g.speed_scale = std::sqrt(2 * gravity * h.outlet_width);
    const double below = std::min(h.removal_depth, 0.25 * h.height);
    if (h.shape == HopperSpec::Shape::Cylinder) {
      g.bounds = {{-0.5 * h.width, -0.5 * h.width, -below}, {0.5 * h.width, 0.5 * h.width, h.height}};
      g.three_dimensional = true;
    } else {
      g.bounds = {{-0.5 * h.width, 0, -below}, {0.5 * h.width, h.thickness, h.height}};
    }
    return g;
  }
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < count; ++i) {
    const GrainInstance& q = grains[i];
    lo = glm::min(lo, glm::dvec3(q.x - q.radius, q.y - q.radius, q.z - q.radius));
    hi = glm::max(hi, glm::dvec3(q.x + q.radius, q.y + q.radius, q.z + q.radius));
  }
  for (const auto& w : scene.walls) {
    if (w.kind != WallKind::Rectangle) continue;
    for (double su : {-1.0, 1.0})
      for (double sv : {-1.0, 1.0}) {
        const glm::dvec3 p = w.origin + su * w.half_u * w.axis_u + sv * w.half_v * w.axis_v;
        lo = glm::min(lo, p), hi = glm::max(hi, p);
      }
  }
  const bool framed = lo.x <= hi.x;
  if (!framed) lo = glm::dvec3(-0.5), hi = glm::dvec3(0.5);  // nothing to frame: a unit box
  g.bounds = {lo, hi};
  const glm::dvec3 s = g.bounds.size();
  g.three_dimensional = s.y > 0.25 * std::max(s.x, s.z);
  if (framed) g.speed_scale = std::max(std::sqrt(2 * gravity * s.z), max_speed(grains, count));
  return g;
}

std::vector<std::string> ViewOptions::validate() const {
  std::vector<std::string> e;
  if (width < 16 || width > 16384 || height < 16 || height > 16384)
    e.push_back("--size " + std::to_string(width) + "x" + std::to_string(height) + ": each side must be 16 … 16384 px");
  if (samples < 1 || samples > 16) e.push_back("--samples " + std::to_string(samples) + ": must be 1 … 16");
  if (speed_range && !(speed_range->max > speed_range->min))
    e.push_back("--speed-range: the upper bound must be above the lower one");
  if (!(fov_deg >= 5 && fov_deg <= 120)) e.push_back("--fov: must be 5 … 120 degrees");
  if (!(zoom >= 0.05 && zoom <= 100)) e.push_back("zoom " + std::to_string(zoom) + ": must be 0.05 … 100");
  if (region && !(region->x1 > region->x0 && region->z1 > region->z0))
    e.push_back("--region: give X0:X1,Z0:Z1 in m with X0 < X1 and Z0 < Z1");
  return e;
}

double max_speed(const GrainInstance* grains, std::size_t count) {
  double m2 = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const GrainInstance& q = grains[i];
    m2 = std::max(m2, double(q.vx) * q.vx + double(q.vy) * q.vy + double(q.vz) * q.vz);
  }
  return std::sqrt(m2);
}

double overlay_font(const ViewOptions& o) { return std::max(11.0, std::min(o.width, o.height) / 38.0); }

PixelRect scene_area(const ViewOptions& o) {
  // The strip holds the bar and its labels ("free fall", "0.25"): about 7 font heights.
  const double bar_strip = o.colour_bar ? std::max(0.16 * o.width, 7.0 * overlay_font(o)) : 0.0;
  return {0, 0, std::max(o.width - bar_strip, 1.0), double(o.height)};
}

int fitted_width(const SceneGeometry& g, const ViewOptions& o) {
  Bounds3 b = g.bounds;
  if (o.region) b.lo.x = o.region->x0, b.hi.x = o.region->x1, b.lo.z = o.region->z0, b.hi.z = o.region->z1;
  const glm::dvec3 s = b.size();
  const bool orbit = o.camera == ViewOptions::CameraKind::Orbit ||
                     (o.camera == ViewOptions::CameraKind::Auto && g.three_dimensional);
  const double scene = o.height * (orbit ? 1.0 : s.x / std::max(s.z, 1e-12)) +
                       (o.inset ? 1.3 * o.height : 0.0);  // px; an inset of 6 D0 × 3 D0 beside it
  double total = scene;
  for (int k = 0; k < 8 && o.colour_bar; ++k) {  // the strip depends on the width: a few fixed-point steps
    ViewOptions t = o;
    t.width = static_cast<int>(std::ceil(total));
    total = scene + (t.width - scene_area(t).width);
  }
  const int w = 2 * static_cast<int>(std::ceil(0.5 * total));
  return std::clamp(w, 16, 16384);
}

PixelRect colour_bar_rect(const ViewOptions& o) {
  const PixelRect area = scene_area(o);
  const double strip = o.width - area.width;
  // Room above for the title and the "faster" cap (3.6 fonts), below for the free-fall legend (4).
  const double font = overlay_font(o);
  const double top = std::max(0.22 * o.height, 3.6 * font);
  return {area.width + 0.08 * strip, top, std::max(0.14 * strip, 8.0),
          std::max(std::min(0.56 * o.height, o.height - top - 4.0 * font), 8.0)};
}

namespace {

// The pixel rectangle that the corners of `b` project to.
PixelRect projected(const Camera& c, const Bounds3& b) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (double x : {b.lo.x, b.hi.x})
    for (double y : {b.lo.y, b.hi.y})
      for (double z : {b.lo.z, b.hi.z}) {
        const glm::dvec3 p = c.to_pixel({x, y, z});
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      }
  return {x0, y0, x1 - x0, y1 - y0};
}

bool overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

// The field's texels through the colour map over `range`, translucent so that the grains show through;
// masked cells (too few samples) marked for hatching, cells not `shown` left out.
HeatMapLayer heat_map_layer(const Grid2D& grid, const std::vector<std::uint8_t>& shown, const Bounds3& bounds,
                            ColourMap map, const ColourRange& range) {
  HeatMapLayer h;
  const float y = float(bounds.lo.y + 1e-3 * bounds.size().y);  // the front of the box
  h.origin = {float(grid.x0), y, float(grid.z0)};
  h.edge_u = {float(grid.nx * grid.cell), 0, 0};
  h.edge_v = {0, 0, float(grid.nz * grid.cell)};
  h.nx = grid.nx, h.nz = grid.nz;
  h.texels.resize(std::size_t(grid.nx) * grid.nz * 4);
  if (!shown.empty() && shown.size() != std::size_t(grid.nx) * grid.nz)
    throw std::invalid_argument("FrameInfo::heat_map_shown: " + std::to_string(shown.size()) + " flags for " +
                                std::to_string(grid.nx * grid.nz) + " cells");
  const double span = range.max > range.min ? range.max - range.min : 1.0;
  for (int k = 0; k < grid.nz; ++k)
    for (int i = 0; i < grid.nx; ++i) {
      const bool ok = grid.is_valid(i, k);
      Rgba8 c = to_rgba8(sample_colour_map(map, ok ? std::clamp((grid.at(i, k) - range.min) / span, 0.0, 1.0) : 0),
                         0.62f);
      if (!ok) c.a = kHatchAlpha;
      if (!shown.empty() && !shown[std::size_t(k) * grid.nx + i]) c.a = 0;
      std::uint8_t* t = &h.texels[(std::size_t(k) * grid.nx + i) * 4];
      t[0] = c.r, t[1] = c.g, t[2] = c.b, t[3] = c.a;
    }
  return h;
}

}  // namespace

RenderScene build_render_scene(const SceneGeometry& g, const ViewOptions& o, const FrameInfo& f, double max_speed_m_s) {
  RenderScene rs;
  rs.width = o.width, rs.height = o.height, rs.samples = o.samples;
  PixelRect area = scene_area(o);
  const bool orbit = o.camera == ViewOptions::CameraKind::Orbit ||
                     (o.camera == ViewOptions::CameraKind::Auto && g.three_dimensional);
  Bounds3 framed = g.bounds;
  if (o.region)
    framed.lo.x = o.region->x0, framed.hi.x = o.region->x1, framed.lo.z = o.region->z0, framed.hi.z = o.region->z1;
  const auto frame = [&] {
    return orbit ? orbit_camera(framed, o.width, o.height, area, o.azimuth_deg, o.elevation_deg, o.fov_deg)
                 : front_view_camera(framed, o.width, o.height, area);
  };
  if (f.heat_map) area.height -= heat_bar_room(o);  // the heat map's bar below the scene
  std::optional<PixelRect> inset;
  if (o.inset && g.outlet_width > 0) inset = inset_rect(g, o, area);
  rs.camera = frame();
  // Where the HUD would cover the scene (a portrait or small frame, a wide hopper), the scene is framed
  // below it instead. The decision takes the room of the HUD's widest lines, not this frame's, so that
  // every frame of a run is framed alike.
  const std::vector<std::string> lines = hud_lines(g, f);
  const PixelRect hud = hud_layout_rect(o, g, f);
  if (o.hud && overlap(hud, projected(rs.camera, framed)) && area.height > 2 * (hud.y + hud.height)) {
    area.y = hud.y + hud.height, area.height -= area.y;
    rs.camera = frame();
  }
  if (o.zoom != 1.0 || o.pan_x_px != 0 || o.pan_y_px != 0) {
    // In NDC: scale about the centre, then shift (pixel y runs down, NDC y up).
    glm::dmat4 m(1.0);
    m[0][0] = m[1][1] = o.zoom;
    m[3][0] = 2.0 * o.pan_x_px / o.width;
    m[3][1] = -2.0 * o.pan_y_px / o.height;
    rs.camera.projection = m * rs.camera.projection;
  }

  rs.grains.colour_map = o.colour_map;
  rs.grains.speed_range = o.speed_range ? *o.speed_range
                                        : auto_range(g.speed_scale > 0 ? g.speed_scale : max_speed_m_s);
  rs.grains.highlight_free_fall = o.highlight_free_fall;
  rs.grains.free_fall_epsilon = float(g.free_fall_epsilon);
  rs.grains.largest_radius = float(g.largest_radius);
  // The framed box's nearest corner in eye space (the eye looks along −z): the largest point sprite's
  // depth. None when the eye is inside the box or beside its front.
  double front_z = -1e300;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 corner{k & 1 ? g.bounds.hi.x : g.bounds.lo.x, k & 2 ? g.bounds.hi.y : g.bounds.lo.y,
                            k & 4 ? g.bounds.hi.z : g.bounds.lo.z};
    front_z = std::max(front_z, (rs.camera.view * glm::dvec4(corner, 1.0)).z);
  }
  rs.grains.nearest_depth = front_z < 0 ? float(-front_z) : 0.0f;
  if (o.dim_recycled && g.outlet_z > -1e300) {
    rs.grains.dim_below_z = float(g.outlet_z);
    rs.grains.dim_free_above_z = float(g.outlet_z + 2 * g.outlet_width);
  }

  // Walls: the direction towards the camera is the inverse view's z axis.
  const glm::dmat4 inv = glm::inverse(rs.camera.view);
  const glm::dvec3 to_camera = glm::normalize(glm::dvec3(inv[2]));
  for (std::size_t k = 0; k < g.walls.size(); ++k) {
    Wall<double> w = g.walls[k];
    if (static_cast<int>(k) == g.outlet_wall) w.slot_open = f.outlet_open;
    append_wall_mesh(w, g.bounds, to_camera, WallStyle{}, rs.wall_triangles);
  }

  if (f.heat_map)
    rs.heat_map = heat_map_layer(*f.heat_map, f.heat_map_shown, g.bounds, ColourMap::Turbo, f.heat_map_range);

  // The arch in the x–z plane through the centre of the bounds (the axis of a silo).
  add_arch(g, o, f, orbit ? 0.0 : g.bounds.centre().y, rs);
  if (inset) add_inset(g, o, *inset, f, rs);
  if (o.colour_bar)
    add_colour_bar(o, rs.grains, !(max_speed_m_s >= 0) || max_speed_m_s > rs.grains.speed_range.max, rs);
  if (o.hud) add_hud(o, lines, rs);
  if (f.heat_map) add_heat_bar(o, area, f, rs);
  return rs;
}

}  // namespace sg::render
