#include "apps/sandglass/snapshot_drawing.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/io/text.h"
#include "core/scene/scene_loader.h"
#include "core/sim/snapshot_scene.h"
#include "render/scene_builder.h"

namespace sg::app {

std::string describe_scene(const Scene& s) {
  if (!s.hopper) return printf_string("a scene \"%s\" of %zu walls", s.name.c_str(), s.walls.size());
  const HopperSpec& h = *s.hopper;
  if (h.shape == HopperSpec::Shape::Cylinder)
    return printf_string("a silo \"%s\" %g m across, outlet %g m", s.name.c_str(), h.width, h.outlet_width);
  return printf_string("a quasi-2D hopper \"%s\" %g m wide and %g m thick, outlet %g m", s.name.c_str(), h.width,
                       h.thickness, h.outlet_width);
}

namespace {

// For a snapshot that carries no scene: do its grains fit `scene`? Every centre within the framed
// bounds grown by a grain diameter (1 % may stray), and a thin slab of grains only in a quasi-2D scene.
void check_grains_fit(const std::string& snapshot, const std::string& scene_path, const Scene& scene,
                      const ParticleState& grains) {
  const render::SceneGeometry g = render::scene_geometry(scene);
  double pad = 0;
  for (double r : grains.radius) pad = std::max(pad, 2 * r);
  std::size_t outside = 0;
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const glm::dvec3 c(grains.x[i], grains.y[i], grains.z[i]);
    lo = glm::min(lo, c), hi = glm::max(hi, c);
    outside += glm::any(glm::lessThan(c, g.bounds.lo - pad)) || glm::any(glm::greaterThan(c, g.bounds.hi + pad));
  }
  const std::string what = "--scene " + scene_path + " (" + describe_scene(scene) + ") does not fit " + snapshot;
  const std::string fix = ": give the scene file of the run that wrote it";
  if (outside > grains.size() / 100)
    throw std::runtime_error(what +
                             printf_string(": %zu of its %zu grains lie outside its walls", outside, grains.size()) +
                             fix);
  const glm::dvec3 s = hi - lo;
  if (g.three_dimensional && grains.size() > 10 && s.y < 0.25 * std::max(s.x, s.z))
    throw std::runtime_error(what +
                             printf_string(": its grains lie in a slab %.3g m thick, as in a quasi-2D "
                                           "hopper, not in this 3D scene",
                                           s.y + pad) +
                             fix);
}

}  // namespace

SnapshotDrawing snapshot_drawing(const std::string& snapshot_path, const std::string& scene_path,
                                 const ParticleState& grains, const SnapshotExtras& extras) {
  SnapshotDrawing d;
  const std::optional<SnapshotScene> carried = snapshot_scene_from(extras, snapshot_path);
  if (carried) {
    d.scene = scene_of(*carried), d.has_scene = true;
    if (carried->outlet_wall >= 0) d.outlet_open = carried->walls[carried->outlet_wall].slot_open;
    if (carried->frame_speed_range)
      d.speed_range = render::ColourRange{carried->frame_speed_range->first, carried->frame_speed_range->second};
  }
  if (!scene_path.empty()) {
    LoadedScene ls = load_scene_file(scene_path);
    for (const auto& w : ls.warnings) d.warnings.push_back(w);
    if (carried && !same_walls(ls.scene.walls, carried->walls))
      throw std::runtime_error("--scene " + scene_path + " (" + describe_scene(ls.scene) + ") is not the scene of " +
                               snapshot_path + " (" + describe_scene(d.scene) +
                               "): its walls differ; leave out "
                               "--scene to draw the snapshot with the scene it carries");
    if (!carried) {
      check_grains_fit(snapshot_path, scene_path, ls.scene, grains);
      d.warnings.push_back(snapshot_path + " carries no scene (written by an older sandglass): drawn in the walls of " +
                           scene_path + ", the outlet open or closed as its settle_time has it");
    }
    d.scene = std::move(ls.scene), d.has_scene = true;
    if (carried) d.scene.statistics.epsilon = carried->free_fall_epsilon;  // the ε of the grains' flags
  }
  if (!d.has_scene) {
    d.scene.name = std::filesystem::path(snapshot_path).stem().string();  // the HUD's title
    d.warnings.push_back(snapshot_path +
                         " carries no scene (written by an older sandglass): no walls, the grains "
                         "framed alone, speeds coloured up to its fastest grain; give --scene with the run's scene "
                         "file to draw it as the run's frames did");
  }
  if (extras.free_fall.empty())
    d.warnings.push_back(snapshot_path + " has no free-fall flags (written by an older sandglass): no grain is "
                                         "marked as free-falling");
  return d;
}

}  // namespace sg::app
