// Clicking a grain: the ray through a pixel of the view against the grains of a host view (nearest
// sphere hit), and what the inspector shows of the grain hit — its state and its contact partners,
// the grains whose surfaces overlap it. No OpenGL here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/state/particle_state.h"
#include "render/camera.h"
#include "render/render_scene.h"

namespace sg::gui {

// The index (view order) of the grain whose surface the ray through pixel (x, y) of `camera`'s image
// meets first (x right, y down from the top-left corner, px), or none.
std::optional<std::size_t> pick_grain(const render::Camera& camera, double x, double y, const ParticleView& grains);

struct GrainReport {
  int id = -1;
  Vec3d position{0, 0, 0};          // m
  Vec3d velocity{0, 0, 0};          // m/s
  Vec3d angular_velocity{0, 0, 0};  // rad/s
  Vec3d acceleration{0, 0, 0};      // F/m at the last force evaluation, gravity included, m/s²
  double radius = 0;                // m
  int contacts = 0;                 // grains and walls touching it at the last force evaluation
  std::vector<int> partner_ids;     // grains whose surfaces overlap it (|x_i − x_j| < r_i + r_j), by id
  std::vector<std::size_t> partner_index;  // the same grains, view order
};

// The report of grain `index` of `grains` (a host view).
GrainReport grain_report(const ParticleView& grains, std::size_t index);

// One line for logs and the test that clicks a grain:
// "picked grain 12 position 0.01 0 0.05 m velocity … m/s angular_velocity … rad/s acceleration … m/s^2
//  contacts 4 partners 3,7,9"; numbers with 9 significant digits.
std::string report_line(const GrainReport& report);

// Rings around grains as overlay triangles (px): drawn around the picked grain and its partners.
// `radius` m; the ring is `width_px` wide, just outside the grain's outline as `camera` draws it.
void append_grain_ring(const render::Camera& camera, const Vec3d& centre, double radius, double width_px,
                       render::Rgba8 colour, std::vector<render::OverlayVertex>& out);

}  // namespace sg::gui
