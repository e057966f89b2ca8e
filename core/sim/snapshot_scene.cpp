#include "core/sim/snapshot_scene.h"

#include <cmath>
#include <stdexcept>

namespace sg {

namespace {

constexpr int kWallValues = 18;
constexpr int kHopperValues = 8;

void put3(std::vector<double>& out, const Vec3d& v) { out.insert(out.end(), {v.x, v.y, v.z}); }
Vec3d get3(const double* p) { return {p[0], p[1], p[2]}; }

VtuFieldArray numbers(const std::string& name, int components, std::vector<double> values) {
  VtuFieldArray f;
  f.name = name, f.components = components, f.values = std::move(values);
  return f;
}

// The values of array `name`: `components` a tuple and `tuples` of them (any count if < 0).
const std::vector<double>& values_of(const SnapshotExtras& e, const std::string& path, const std::string& name,
                                     int components, int tuples) {
  const VtuFieldArray* f = e.field(name);
  const std::string where = "'" + path + "': the scene it carries ";
  if (!f) throw std::runtime_error(where + "has no " + name + " array (the snapshot is damaged)");
  if (f->is_text || f->components != components ||
      (tuples >= 0 && f->values.size() != std::size_t(components) * std::size_t(tuples)))
    throw std::runtime_error(where + "has a malformed " + name + " array: expected " +
                             (tuples >= 0 ? std::to_string(tuples) : std::string("any number of")) +
                             " Float64 tuples of " + std::to_string(components));
  for (double v : f->values)
    if (!std::isfinite(v)) throw std::runtime_error(where + "has a value in " + name + " that is not a finite number");
  return f->values;
}

bool near(const Vec3d& a, const Vec3d& b) { return glm::length(a - b) <= 1e-6; }

}  // namespace

SnapshotScene snapshot_scene(const Scene& scene, bool outlet_open,
                             std::optional<std::pair<double, double>> frame_speed_range) {
  SnapshotScene s;
  s.name = scene.name;
  s.gravity = scene.gravity;
  s.walls = scene.walls;
  s.outlet_wall = scene.outlet_wall;
  if (s.outlet_wall >= 0 && s.outlet_wall < int(s.walls.size())) s.walls[s.outlet_wall].slot_open = outlet_open;
  if (scene.hopper) {
    const HopperSpec& h = *scene.hopper;
    HopperSpec kept;
    kept.shape = h.shape, kept.width = h.width, kept.thickness = h.thickness, kept.height = h.height;
    kept.outlet_width = h.outlet_width, kept.removal_depth = h.removal_depth, kept.settle_time = h.settle_time;
    kept.sizes.diameter = h.sizes.largest();
    s.hopper = kept;
  }
  s.free_fall_epsilon = scene.statistics.epsilon, s.min_samples = scene.statistics.min_samples;
  s.frame_speed_range = frame_speed_range;
  return s;
}

Scene scene_of(const SnapshotScene& s) {
  Scene scene;
  scene.name = s.name;
  scene.gravity = s.gravity;
  scene.walls = s.walls;
  scene.outlet_wall = s.outlet_wall;
  scene.hopper = s.hopper;
  if (s.hopper) scene.type = Scene::Type::Hopper, scene.silo = s.hopper->shape == HopperSpec::Shape::Cylinder;
  scene.statistics.epsilon = s.free_fall_epsilon;
  scene.statistics.epsilons = {s.free_fall_epsilon};
  scene.statistics.min_samples = s.min_samples;
  return scene;
}

void add_snapshot_scene(const SnapshotScene& s, SnapshotExtras& extras) {
  VtuFieldArray name;
  name.name = "SceneName", name.is_text = true, name.text = s.name;
  extras.field_data.push_back(name);
  std::vector<double> gravity;
  put3(gravity, s.gravity);
  extras.field_data.push_back(numbers("Gravity", 3, gravity));
  std::vector<double> walls;
  for (const Wall<double>& w : s.walls) {
    walls.push_back(double(static_cast<int>(w.kind)));
    put3(walls, w.origin), put3(walls, w.normal), put3(walls, w.axis_u), put3(walls, w.axis_v);
    walls.insert(walls.end(), {w.half_u, w.half_v, w.slot_half_width, w.slot_open ? 1.0 : 0.0, double(w.material)});
  }
  extras.field_data.push_back(numbers("Walls", kWallValues, walls));
  extras.field_data.push_back(numbers("OutletWall", 1, {double(s.outlet_wall)}));
  if (s.hopper) {
    const HopperSpec& h = *s.hopper;
    extras.field_data.push_back(numbers("Hopper", kHopperValues,
                                        {h.shape == HopperSpec::Shape::Cylinder ? 1.0 : 0.0, h.width, h.thickness,
                                         h.height, h.outlet_width, h.removal_depth, h.sizes.largest(), h.settle_time}));
  }
  extras.field_data.push_back(numbers("Statistics", 2, {s.free_fall_epsilon, s.min_samples}));
  if (s.frame_speed_range)
    extras.field_data.push_back(numbers("FrameSpeedRange", 2,
                                        {s.frame_speed_range->first, s.frame_speed_range->second}));
}

std::optional<SnapshotScene> snapshot_scene_from(const SnapshotExtras& e, const std::string& path) {
  if (!e.field("Walls") && !e.field("SceneName")) return std::nullopt;
  SnapshotScene s;
  const VtuFieldArray* name = e.field("SceneName");
  if (!name || !name->is_text)
    throw std::runtime_error("'" + path + "': the scene it carries has no SceneName text (the snapshot is damaged)");
  s.name = name->text;
  s.gravity = get3(values_of(e, path, "Gravity", 3, 1).data());
  const std::vector<double>& walls = values_of(e, path, "Walls", kWallValues, -1);
  for (std::size_t k = 0; k < walls.size(); k += kWallValues) {
    const double* p = &walls[k];
    if (p[0] != 0 && p[0] != 1 && p[0] != 2 && p[0] != 3)
      throw std::runtime_error("'" + path + "': the scene it carries has a wall of unknown kind " +
                               std::to_string(p[0]));
    Wall<double> w;
    w.kind = static_cast<WallKind>(int(p[0]));
    w.origin = get3(p + 1), w.normal = get3(p + 4), w.axis_u = get3(p + 7), w.axis_v = get3(p + 10);
    w.half_u = p[13], w.half_v = p[14], w.slot_half_width = p[15], w.slot_open = p[16] != 0;
    w.material = int(p[17]);
    s.walls.push_back(w);
  }
  s.outlet_wall = int(values_of(e, path, "OutletWall", 1, 1)[0]);
  if (s.outlet_wall < -1 || s.outlet_wall >= int(s.walls.size()))
    throw std::runtime_error("'" + path + "': the scene it carries names outlet wall " + std::to_string(s.outlet_wall) +
                             " of " + std::to_string(s.walls.size()));
  if (e.field("Hopper")) {
    const std::vector<double>& v = values_of(e, path, "Hopper", kHopperValues, 1);
    HopperSpec h;
    h.shape = v[0] != 0 ? HopperSpec::Shape::Cylinder : HopperSpec::Shape::Quasi2D;
    h.width = v[1], h.thickness = v[2], h.height = v[3], h.outlet_width = v[4], h.removal_depth = v[5];
    h.sizes.diameter = v[6], h.settle_time = v[7];
    if (!(h.width > 0 && h.height > 0 && h.outlet_width > 0))
      throw std::runtime_error("'" + path + "': the scene it carries has a hopper without width, height or outlet");
    s.hopper = h;
  }
  const std::vector<double>& stats = values_of(e, path, "Statistics", 2, 1);
  s.free_fall_epsilon = stats[0], s.min_samples = stats[1];
  if (e.field("FrameSpeedRange")) {
    const std::vector<double>& r = values_of(e, path, "FrameSpeedRange", 2, 1);
    s.frame_speed_range = std::pair{r[0], r[1]};
  }
  return s;
}

bool same_walls(const std::vector<Wall<double>>& a, const std::vector<Wall<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Wall<double>&p = a[k], &q = b[k];
    if (p.kind != q.kind || !near(p.origin, q.origin) || !near(p.normal, q.normal)) return false;
    if (std::abs(p.half_u - q.half_u) > 1e-6 || std::abs(p.slot_half_width - q.slot_half_width) > 1e-6) return false;
    if (p.kind == WallKind::Rectangle &&
        (!near(p.axis_u, q.axis_u) || !near(p.axis_v, q.axis_v) || std::abs(p.half_v - q.half_v) > 1e-6))
      return false;
  }
  return true;
}

}  // namespace sg
