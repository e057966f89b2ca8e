// Stage 1 of the renderer: simulation quantities → RenderScene (no OpenGL). The app fills FrameInfo
// from the simulation; the geometry comes from the constant Scene once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/state/grain_instance.h"
#include "core/stats/contour.h"
#include "render/render_scene.h"

namespace sg::render {

// What the renderer needs of the constant scene.
struct SceneGeometry {
  std::string name;
  std::vector<Wall<double>> walls;
  Bounds3 bounds;                  // what the camera frames, m
  bool three_dimensional = false;  // a silo, or an explicit scene that is not thin in y
  double free_fall_epsilon = 0.1;  // the statistics' ε
  int outlet_wall = -1;            // index in `walls` of the wall with the outlet (-1: none)
  double outlet_width = 0;         // D0, m (0: none): the arch's label gives its height in D0
  double outlet_z = -1e300;        // height of the outlet's plane, m (hoppers and silos)
  // The top of the automatic speed range, m/s, the same for every frame of a run so that a colour means
  // one speed throughout a movie: √(2 |g| D0) for a hopper or silo (the free fall from an arch one
  // outlet width high, about the speed of the grains leaving the outlet, so the flowing region spans
  // the colour map and the jet below saturates), else √(2 |g| H) over the framed height H or the
  // fastest grain given, whichever is larger; 0: unknown (the frame's fastest grain then).
  double speed_scale = 0;
  double largest_radius = 0;  // m: the scene's largest grain (0: unknown)
};

// Walls, bounds, ε and speed scale of `scene`. Hoppers and silos are framed from the outlet's removal plane to the
// top of the walls; explicit scenes by their grains (`grains`, may be null) and finite walls.
SceneGeometry scene_geometry(const Scene& scene, const GrainInstance* grains = nullptr, std::size_t count = 0);

// How to draw; every field says its default.
struct ViewOptions {
  int width = 1280, height = 720;  // px, 16 … 16384
  int samples = 4;                 // multisampling, 1 (none) … 16
  ColourMap colour_map = ColourMap::Viridis;
  std::optional<ColourRange> speed_range;  // fixed m/s range; none = auto (0 … a nice bound ≥ speed_scale)
  bool highlight_free_fall = true;
  enum class CameraKind { Auto, Front, Orbit } camera = CameraKind::Auto;  // Auto: front for quasi-2D, orbit for 3D
  double azimuth_deg = 30, elevation_deg = 20, fov_deg = 30;               // orbit camera
  // Zoom about the image centre (1: the scene framed as above; 0.05 … 100) and pan, px (x right,
  // y down), applied after the framing: the interactive view's camera (gui/).
  double zoom = 1.0, pan_x_px = 0, pan_y_px = 0;
  bool colour_bar = true, hud = true;
  // Grains that are not part of the flow drawn dimmed: below the outlet (leaving, to be recycled) and
  // free-falling more than 2 D0 above it (recycled grains raining onto the fill).
  bool dim_recycled = false;
  // The part of the scene to frame, x0 < x1 and z0 < z1 in m (e.g. the outlet region), instead of the
  // whole scene; the zoom and pan apply after it.
  struct Region {
    double x0, x1, z0, z1;
  };
  std::optional<Region> region;
  // A magnified inset of the outlet region (6 D0 × 3 D0, from D0/2 below the outlet) in the top-right
  // corner of the scene, with the arches of FrameInfo::arches and the ideal semicircle, each labelled
  // with its h/D0 (hoppers and silos).
  bool inset = false;
  double contour_width_px = 0;  // 0: height / 240, at least 2 px

  // Problems a user can act on, each naming the option; empty if fine.
  std::vector<std::string> validate() const;
};

// What changes from frame to frame.
struct FrameInfo {
  double time = 0;           // s
  bool outlet_open = false;  // the run's outlet: its gate is drawn only while closed
  std::optional<long long> grains_in_hopper;
  std::optional<double> flow_rate;            // kg/s
  std::optional<Polyline> arch;               // a statistical arch, x–z, m
  std::string arch_definition = "free-fall";  // its definition: its colour (arch_colour) and label with h/D0
  // Every arch definition found (definition, contour), for the inset.
  std::vector<std::pair<std::string, Polyline>> arches;
  std::string arch_note;  // a HUD line where there is no arch: why there is none yet
  // A field drawn semi-transparent over the grains through the turbo map over heat_map_range, cells
  // with too few samples hatched, with a colour bar of its own titled heat_map_title (name and unit).
  // heat_map_shown (one flag per cell, or empty: all) leaves out the cells outside the region that the
  // field describes (above the bed: the recycled grains' rain).
  std::optional<Grid2D> heat_map;
  std::vector<std::uint8_t> heat_map_shown;
  std::string heat_map_title;
  ColourRange heat_map_range{0, 1};
};

// The colour of an arch definition ("free-fall", "contact-number", "velocity"; another: grey), the same
// in the frame, the inset and its legend.
Rgba8 arch_colour(const std::string& definition);

// The frame width, px, at which a front view of the framed part of `geometry` (the region, or all of
// it) fills `options.height` with the colour bar's strip beside it: the "fit the scene" frame of
// `--size auto`, rounded up to an even number (movies need one), 16 … 16384.
int fitted_width(const SceneGeometry& geometry, const ViewOptions& options);

// Largest |v| of the instances, m/s (0 for none): the auto speed range.
double max_speed(const GrainInstance* grains, std::size_t count);

// The frame's description. `max_speed_m_s`, the frame's fastest grain (< 0: not known), sets the auto
// range only where the geometry has no speed scale, and marks speeds above the range on the colour bar.
RenderScene build_render_scene(const SceneGeometry& geometry, const ViewOptions& options, const FrameInfo& frame,
                               double max_speed_m_s);

// Font height of the overlays' text, px: from the frame's shorter side, so that a portrait frame does
// not get the font of its height.
double overlay_font(const ViewOptions& options);
// The rectangle the scene is framed in (the colour bar takes a strip on the right; the scene is framed
// below the HUD where the HUD would cover it).
PixelRect scene_area(const ViewOptions& options);
// The colour bar's gradient rectangle.
PixelRect colour_bar_rect(const ViewOptions& options);

}  // namespace sg::render
