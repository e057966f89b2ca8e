#include "core/scene/degrees_of_freedom.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace sg {

namespace {

int line_of_physics_key(const toml::table& doc, const char* key) {
  const toml::table* physics = doc.get("physics") ? doc.get("physics")->as_table() : nullptr;
  if (!physics) return 0;
  const toml::node* n = physics->get(key);
  return line_of_node(n ? *n : *physics);
}

// "grain 3" or "grains 3, 8, 11 and 40 more" (indices from 0, in file order).
std::string grain_list(const std::vector<std::size_t>& bad) {
  std::ostringstream s;
  s << (bad.size() == 1 ? "grain " : "grains ");
  for (std::size_t k = 0; k < bad.size() && k < 3; ++k) s << (k ? ", " : "") << bad[k];
  if (bad.size() > 3) s << " and " << bad.size() - 3 << " more";
  return s.str();
}

bool along_y(const Vec3d& v) { return v.x == 0 && v.z == 0 && v.y != 0; }

const char* kind_name(WallKind k) {
  switch (k) {
    case WallKind::Plane: return "plane";
    case WallKind::Rectangle: return "rectangle";
    case WallKind::Disc: return "disc";
    case WallKind::Cylinder: return "cylinder";
  }
  return "wall";
}

// Why wall `w` would push a grain of the plane y = y0 (radius up to r_max) out of it; "" if it cannot.
std::string planar_wall_problem(const Wall<double>& w, double y0, double r_max) {
  const double gap = std::abs(y0 - w.origin.y);  // distance of the plane from a wall facing ±y
  const bool faces_y = along_y(w.normal);
  if (w.kind == WallKind::Cylinder) return faces_y ? "" : "its axis is not along y";
  if (faces_y) return gap >= r_max ? "" : "it faces ±y and is closer than a grain radius to the plane y = y0";
  if (w.normal.y != 0) return "its normal is neither along y nor perpendicular to it";
  if (w.kind == WallKind::Plane) return "";
  if (w.kind == WallKind::Disc) return "a disc perpendicular to the plane has a round rim that pushes along y";
  // A rectangle standing on the plane must reach across y0 along an axis ±y, else its edge pushes along y.
  const double reach = along_y(w.axis_u) ? w.half_u : along_y(w.axis_v) ? w.half_v : -1.0;
  if (reach < 0) return "neither of its axes is along y";
  return gap <= reach ? "" : "it does not reach across the plane y = y0";
}

}  // namespace

void check_degrees_of_freedom(const toml::table& doc, const Scene& s, Diagnostics& diag) {
  if (!s.rotation) {
    std::vector<std::size_t> spinning;
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      if (s.grains[i].angular_velocity != Vec3d{0, 0, 0}) spinning.push_back(i);
    if (!spinning.empty())
      diag.error(line_of_physics_key(doc, "rotation"), "physics.rotation",
                 "false freezes spins at 0, but some grains start spinning (" + grain_list(spinning) +
                     "); set their angular_velocity to [0, 0, 0] or rotation = true");
  }
  if (s.dimensions != 2) return;
  const int line = line_of_physics_key(doc, "dimensions");
  const std::string key = "physics.dimensions";
  if (s.silo) {
    diag.error(line, key, "2 needs grains in one plane y = const; a silo is 3D (use dimensions = 3 or a hopper)");
    return;
  }
  if (s.gravity.y != 0) diag.error(line, key, "2 needs gravity in the x–z plane; physics.gravity has a y component");
  if (s.grains.empty()) return;
  const double y0 = s.grains[0].position.y;
  std::vector<std::size_t> off_plane, moving_y, tilted_spin;
  double r_max = 0;
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    const ExplicitGrain& g = s.grains[i];
    r_max = std::max(r_max, g.radius);
    if (g.position.y != y0) off_plane.push_back(i);
    if (g.velocity.y != 0) moving_y.push_back(i);
    if (g.angular_velocity.x != 0 || g.angular_velocity.z != 0) tilted_spin.push_back(i);
  }
  std::ostringstream plane;
  plane << "y = " << y0 << " m (grain 0's)";
  if (!off_plane.empty())
    diag.error(line, key, "2 needs every grain in one plane " + plane.str() + "; off it: " + grain_list(off_plane));
  if (!moving_y.empty())
    diag.error(line, key, "2 needs velocity y = 0; moving along y: " + grain_list(moving_y));
  if (!tilted_spin.empty())
    diag.error(line, key, "2 allows spin about y only (angular_velocity = [0, w, 0]); spinning about x or z: " +
                              grain_list(tilted_spin));
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const std::string why = planar_wall_problem(s.walls[w], y0, r_max);
    if (!why.empty())
      diag.error(line, key, "2 needs walls that act in the x–z plane; wall " + std::to_string(w) + " (" +
                                kind_name(s.walls[w].kind) + ") cannot: " + why);
  }
}

}  // namespace sg
