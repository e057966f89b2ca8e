// Scene file → Scene. Each section has its own reader function; every key read here is listed with
// its default and unit in docs/scenes.md.
#include "core/scene/scene_loader.h"

#include "core/scene/degrees_of_freedom.h"

#include <cstdio>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "core/scene/hopper_builder.h"
#include "core/scene/lab_bounds.h"
#include "core/scene/material_section.h"
#include "core/io/atomic_file.h"
#include "core/io/text.h"
#include "core/scene/replicas.h"
#include "core/scene/stability_section.h"
#include "core/scene/time_step.h"

namespace sg {

namespace {

constexpr double kMaxGravity = 1e5;  // m/s², physics.gravity's largest magnitude (docs/scenes.md)

// A number in 3 significant digits, rounded down (a limit that the number printed stays under).
std::string shortest(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  if (std::strtod(b, nullptr) > v) std::snprintf(b, sizeof b, "%.3g", v * (1 - 5e-3));
  return b;
}

void read_scene_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("scene");
  if (!t) {
    top.require(false, "scene", "missing [scene] table with at least type = \"hopper\", \"silo\" or \"particles\"");
    return;
  }
  TomlReader r(*t, "scene", top.diagnostics());
  if (r.has("name")) {
    s.name = r.string("name", s.name);
    // The name is the default output folder, sandglass-output/<name>: one path component, so that a run
    // never writes outside sandglass-output/.
    // Control characters (C0, DEL, C1) are refused too: a terminal would act on them when the name is
    // printed; the message shows them escaped.
    r.require(!s.name.empty() && s.name != "." && s.name != ".." && s.name.find_first_of("/\\") == std::string::npos &&
                  !has_control_character(s.name),
              "name",
              "\"" + printable(s.name) +
                  "\" cannot name the output folder sandglass-output/<name>: give a name without "
                  "'/', '\\' or control characters (U+0000–U+001F, U+007F–U+009F), other than \".\" and \"..\" "
                  "(e.g. \"hopper_6d\")");
  }
  if (!r.has("type")) r.require(false, "type", "missing; one of \"hopper\", \"silo\", \"particles\"");
  const std::string type = r.choice("type", "particles", {"hopper", "silo", "particles"});
  s.type = type == "particles" ? Scene::Type::Particles : Scene::Type::Hopper;
  s.silo = type == "silo";
  const long long seed = r.integer("seed", 1);
  r.require(seed >= 0, "seed", "must be ≥ 0");
  s.seed = static_cast<std::uint64_t>(seed);
  r.finish();
}

void read_time_section(TomlReader& top, Scene& s) {
  static const toml::table empty;
  const toml::table* t = top.table("time");
  TomlReader r(t ? *t : empty, "time", top.diagnostics());
  if (!t) top.require(false, "time", "missing [time] table (end_time and dt or dt_fraction)");
  const auto dt = r.optional_number("dt", "s");
  const auto frac = r.optional_number("dt_fraction", "fraction of the Rayleigh time");
  if (dt && frac) r.require(false, "dt", "give either dt or dt_fraction, not both");
  if (t && !dt && !frac) r.require(false, "dt_fraction", "missing; give dt (s) or dt_fraction (of T_R)");
  if (dt) r.require(*dt > 0, "dt", "must be > 0 s");
  if (frac) r.require(*frac > 0, "dt_fraction", "must be > 0");
  s.dt = dt.value_or(0.0);
  s.dt_fraction = dt ? 0.0 : frac.value_or(0.0);
  s.end_time = t ? r.required_number("end_time", "s") : 0.0;
  r.require(!t || s.end_time > 0, "end_time", "must be > 0 s");
  s.allow_unsafe_dt = r.boolean("allow_unsafe_dt", false);
  s.expected_impact_speed = r.number("expected_impact_speed", 0.0, "m/s");
  r.require(s.expected_impact_speed >= 0, "expected_impact_speed", "must be ≥ 0 m/s (0: derive it)");
  r.finish();
}

void read_output_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("output");
  if (!t) return;
  TomlReader r(*t, "output", top.diagnostics());
  s.snapshot_every = r.number("snapshot_every", s.snapshot_every, "s");
  r.require(s.snapshot_every >= 0, "snapshot_every", "must be ≥ 0 s (0: no snapshots)");
  s.timeseries_every = r.number("timeseries_every", s.timeseries_every, "s");
  r.require(s.timeseries_every >= 0, "timeseries_every", "must be ≥ 0 s (0: every 1/200 of the run)");
  // A number is simulated seconds; a string a wall-clock time or "off" (checkpoint_cadence.h). Read
  // (and so known to the unknown-key message) whether it is there or not.
  std::optional<std::string> text;
  if (r.is_string("checkpoint_every")) text = r.string("checkpoint_every", "");
  else if (auto v = r.optional_number("checkpoint_every", "s")) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", *v);
    text = b;
  }
  if (text) {
    std::string why;
    const auto c = parse_checkpoint_cadence(*text, why);
    r.require(c.has_value(), "checkpoint_every", "\"" + *text + "\": " + why);
    if (c) s.checkpoint_every = *c;
  }
  r.finish();
}

void read_physics_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("physics");
  if (!t) return;
  TomlReader r(*t, "physics", top.diagnostics());
  s.gravity = r.vec3("gravity", s.gravity, "m/s²");
  // Beyond any centrifuge's field the energies overflow (|g| H m) and every derived time is meaningless.
  const double g = std::hypot(s.gravity.x, s.gravity.y, s.gravity.z);  // no overflow at 1e300
  r.require(g <= kMaxGravity, "gravity",
            "|g| = " + shortest(g) + " m/s² is beyond " + shortest(kMaxGravity) +
                " m/s² (10^4 g; laboratory centrifuges reach a few thousand g); give it in m/s², e.g. [0, 0, -9.81]");
  const std::string normal = r.choice("normal_force", "non_attractive", {"non_attractive", "attractive"});
  s.normal_model = normal == "attractive" ? NormalForceModel::Attractive : NormalForceModel::NonAttractive;
  s.neighbor_skin = r.number("neighbor_skin", s.neighbor_skin, "largest grain diameters");
  r.require(s.neighbor_skin > 0 && s.neighbor_skin <= 2, "neighbor_skin", "must be in (0, 2] diameters");
  s.rebuild_trigger = r.number("rebuild_trigger", s.rebuild_trigger, "fraction of the skin");
  r.require(s.rebuild_trigger > 0 && s.rebuild_trigger <= 1, "rebuild_trigger",
            "must be in (0, 1] of the skin (0.5: no contact can be missed)");
  if (auto z = r.optional_number("removal_below_z", "m")) s.removal_below_z = *z;
  s.rotation = r.boolean("rotation", s.rotation);
  const long long dims = r.integer("dimensions", s.dimensions);
  r.require(dims == 2 || dims == 3, "dimensions", "must be 2 (grains in one plane y = const) or 3");
  s.dimensions = dims == 2 ? 2 : 3;
  r.finish();
}

void read_flow_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("flow");
  if (!t) return;
  TomlReader r(*t, "flow", top.diagnostics());
  s.steady_after = r.number("steady_after", s.steady_after, "s");
  r.require(s.steady_after >= 0, "steady_after", "must be ≥ 0 s");
  r.finish();
}

void read_statistics_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("statistics");
  if (!t) return;
  TomlReader r(*t, "statistics", top.diagnostics());
  StatisticsSpec& st = s.statistics;
  st.enabled = r.boolean("enabled", st.enabled);
  st.sample_every = r.number("sample_every", st.sample_every, "s");
  r.require(st.sample_every > 0, "sample_every", "must be > 0 s");
  st.cell_size = r.number("cell_size", st.cell_size, "largest grain diameters");
  r.require(st.cell_size >= 0.25 && st.cell_size <= 20, "cell_size", "must be in [0.25, 20] diameters");
  st.epsilons = r.number_list("epsilons", st.epsilons, "dimensionless");
  bool in_range = true;
  for (double e : st.epsilons) in_range = in_range && e > 0 && e < 10;
  r.require(in_range, "epsilons", "every ε must be in (0, 10)");
  st.epsilon = r.number("epsilon", st.epsilon, "dimensionless");
  bool listed = false;
  for (double e : st.epsilons) listed = listed || e == st.epsilon;
  if (!listed && st.epsilon > 0) st.epsilons.push_back(st.epsilon);
  r.require(st.epsilon > 0, "epsilon", "must be > 0");
  st.level = r.number("level", st.level, "dimensionless");
  r.require(st.level > 0 && st.level < 1, "level", "must be in (0, 1)");
  st.height = r.number("height", st.height, "m");
  r.require(st.height >= 0, "height", "must be ≥ 0 m (0: min(H, 10 D0))");
  st.min_samples = r.number("min_samples", st.min_samples, "grain-samples");
  r.require(st.min_samples >= 1, "min_samples", "must be ≥ 1");
  st.contact_level = r.number("contact_level", st.contact_level, "contacts per grain");
  r.require(st.contact_level > 0, "contact_level", "must be > 0");
  st.acceleration_level = r.number("acceleration_level", st.acceleration_level, "|g|");
  r.require(st.acceleration_level > 0 && st.acceleration_level < 1, "acceleration_level", "must be in (0, 1)");
  r.finish();
}

// A grain material must be elastic and have a density.
void require_grain_material(TomlReader& r, const std::string& key, const Scene& s, int m) {
  if (m < 0 || m >= static_cast<int>(s.materials.size())) return;
  const Material& mm = s.materials[m];
  r.require(!mm.rigid, key, "material \"" + mm.name + "\" is rigid; grains need an elastic material");
  r.require(mm.density > 0, key, "material \"" + mm.name + "\" has no density; grains need density > 0");
}

void read_particles(TomlReader& top, Scene& s, MaterialIndex& index) {
  const auto tables = top.table_array("particles");
  std::vector<int> lines;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    TomlReader r(*tables[i], "particles[" + std::to_string(i) + "]", top.diagnostics());
    ExplicitGrain g;
    if (!r.has("position")) r.require(false, "position", "missing; [x, y, z] in m is required");
    g.position = r.vec3("position", g.position, "m");
    g.velocity = r.vec3("velocity", g.velocity, "m/s");
    g.angular_velocity = r.vec3("angular_velocity", g.angular_velocity, "rad/s");
    g.radius = r.required_number("radius", "m");
    r.require(g.radius > 0, "radius", "must be > 0 m");
    g.material = index.lookup(r, "material", true, "");
    require_grain_material(r, "material", s, g.material);
    r.finish();
    s.grains.push_back(g);
    lines.push_back(r.line_of("position"));
  }
  // Explicit grains must not start overlapping (a sign of a typo in a position).
  for (std::size_t i = 0; i < s.grains.size(); ++i)
    for (std::size_t j = i + 1; j < s.grains.size(); ++j) {
      const Vec3d d = s.grains[i].position - s.grains[j].position;
      const double reach = s.grains[i].radius + s.grains[j].radius;
      if (s.grains[i].radius > 0 && s.grains[j].radius > 0 && glm::dot(d, d) < reach * reach)
        top.diagnostics().error(lines[j], "particles[" + std::to_string(j) + "].position",
                                "overlaps particles[" + std::to_string(i) + "] (line " + std::to_string(lines[i]) +
                                    "); explicit grains must start apart");
    }
}

void read_walls(TomlReader& top, Scene& s, MaterialIndex& index) {
  std::size_t i = 0;
  for (const toml::table* t : top.table_array("walls")) {
    TomlReader r(*t, "walls[" + std::to_string(i++) + "]", top.diagnostics());
    Wall<double> w;
    const std::string type = r.choice("type", "plane", {"plane", "rectangle"});
    if (!r.has("type")) r.require(false, "type", "missing; one of \"plane\", \"rectangle\"");
    w.material = index.lookup(r, "material", true, "");
    const Vec3d n = r.vec3("normal", {0, 0, 1}, "unit vector");
    const double nlen = std::sqrt(glm::dot(n, n));
    r.require(nlen > 0, "normal", "must not be the zero vector");
    w.normal = nlen > 0 ? n / nlen : Vec3d{0, 0, 1};
    if (type == "plane") {
      w.kind = WallKind::Plane;
      if (!r.has("point")) r.require(false, "point", "missing; a point [x, y, z] on the plane (m)");
      w.origin = r.vec3("point", w.origin, "m");
    } else {
      w.kind = WallKind::Rectangle;
      if (!r.has("center")) r.require(false, "center", "missing; the rectangle centre [x, y, z] (m)");
      w.origin = r.vec3("center", w.origin, "m");
      Vec3d u = r.vec3("axis_u", {1, 0, 0}, "unit vector");
      u -= glm::dot(u, w.normal) * w.normal;
      const double ulen = std::sqrt(glm::dot(u, u));
      r.require(ulen > 1e-12, "axis_u", "must not be parallel to the normal");
      w.axis_u = ulen > 1e-12 ? u / ulen : Vec3d{1, 0, 0};
      w.axis_v = glm::cross(w.normal, w.axis_u);
      w.half_u = 0.5 * r.required_number("size_u", "m");
      w.half_v = 0.5 * r.required_number("size_v", "m");
      r.require(w.half_u > 0, "size_u", "must be > 0 m");
      r.require(w.half_v > 0, "size_v", "must be > 0 m");
      w.slot_half_width = 0.5 * r.number("slot_width", 0.0, "m");
      // (Compared with size_u only once that is valid, so a missing size_u is reported once.)
      r.require(w.slot_half_width >= 0 && (w.half_u <= 0 || w.slot_half_width < w.half_u), "slot_width",
                "must be ≥ 0 and smaller than size_u");
      w.slot_open = r.boolean("slot_open", false);
    }
    r.finish();
    s.walls.push_back(w);
  }
}

LoadedScene parse_document(const toml::table& doc, const std::string& source, Diagnostics& diag) {
  LoadedScene out;
  Scene& s = out.scene;
  s.source_path = source;
  const auto slash = source.find_last_of('/');
  s.name = source.substr(slash == std::string::npos ? 0 : slash + 1);
  if (s.name.size() > 5 && s.name.substr(s.name.size() - 5) == ".toml") s.name.resize(s.name.size() - 5);

  TomlReader top(doc, "", diag);
  MaterialIndex index;
  read_scene_section(top, s);
  read_materials(top, s, index);
  read_time_section(top, s);
  read_output_section(top, s);
  read_physics_section(top, s);
  read_flow_section(top, s);
  read_statistics_section(top, s);
  read_stability_section(top, s);
  read_walls(top, s, index);
  if (s.type == Scene::Type::Hopper) {
    read_hopper(top, s, index.by_name, s.silo ? HopperSpec::Shape::Cylinder : HopperSpec::Shape::Quasi2D);
    read_replicas_section(top, s);
  } else {
    read_replicas_section(top, s);
    read_particles(top, s, index);
    if (s.grains.empty() && diag.errors.empty())
      top.require(false, "particles", "a particles scene needs at least one [[particles]] entry");
  }
  top.finish();
  if (!diag.errors.empty()) throw SceneError(diag.errors);
  check_degrees_of_freedom(doc, s, diag);
  if (!diag.errors.empty()) throw SceneError(diag.errors);
  warn_outside_lab_bounds(doc, s, diag);

  // The time step is judged once everything else is known.
  const TimeStepReport ts = compute_time_step(s);
  // Reported at the line of whichever of dt and dt_fraction set it.
  const std::string dt_key = s.dt > 0 ? "dt" : "dt_fraction";
  const std::string key = "time." + dt_key;
  const toml::table* time = doc.get("time") ? doc.get("time")->as_table() : nullptr;
  const toml::node* dt_node = time ? time->get(dt_key) : nullptr;
  const int line = dt_node ? line_of_node(*dt_node) : time ? line_of_node(*time) : 0;
  std::ostringstream frac;
  frac.precision(3);
  frac << ts.dt_over_rayleigh;
  if (ts.dt_over_rayleigh > kDtRefuseFraction && !s.allow_unsafe_dt)
    diag.error(line, key,
               "dt = " + frac.str() +
                   " T_R exceeds the safe limit 0.5 T_R; lower it or set "
                   "time.allow_unsafe_dt = true to run anyway");
  else if (ts.dt_over_rayleigh > kDtRefuseFraction)
    diag.warning(line, key,
                 "dt = " + frac.str() +
                     " T_R exceeds the safe limit 0.5 T_R; running anyway "
                     "because time.allow_unsafe_dt = true");
  else if (ts.dt_over_rayleigh > kDtWarnFraction)
    diag.warning(line, key, "dt = " + frac.str() + " T_R is above 0.2 T_R; contacts may be under-resolved");
  // The contacts' damping lowers the explicit step's stability limit below the undamped one: a scene of
  // nearly plastic grains (e → 0) blows up at a dt / T_R that is safe for elastic ones.
  if (ts.dt > ts.stable_dt) {
    std::ostringstream m;
    m.precision(3);
    m << "dt = " << ts.dt << " s is above the stability limit " << ts.stable_dt
      << " s of the explicit step with the contacts' damping (" << ts.stable_dt_pair << " contact, damping ratio "
      << ts.stable_damping_ratio << ", at an impact of " << ts.impact_speed << " m/s; docs/physics.md)";
    if (s.allow_unsafe_dt) diag.warning(line, key, m.str() + "; running anyway because time.allow_unsafe_dt = true");
    else
      diag.error(line, key,
                 m.str() + "; lower dt below it (dt_fraction ≤ " + shortest(ts.stable_dt / ts.rayleigh_time) +
                     ") or raise the restitution");
  }
  // A grain that travels more than half the smallest radius in one step can step over a contact
  // (two grains at ±5000 m/s passed through each other): judged on the grains' own speeds.
  double vmax = 0, rmin = std::numeric_limits<double>::infinity();
  for (const ExplicitGrain& g : s.grains) {
    vmax = std::max(vmax, std::sqrt(glm::dot(g.velocity, g.velocity)));
    rmin = std::min(rmin, g.radius);
  }
  if (vmax * ts.dt > 0.5 * rmin) {
    std::ostringstream m;
    m.precision(3);
    m << "the fastest grain (" << vmax << " m/s) travels " << vmax * ts.dt << " m per step of dt = " << ts.dt
      << " s, more than half the smallest radius (" << 0.5 * rmin << " m): contacts could be stepped over";
    if (s.allow_unsafe_dt) diag.warning(line, key, m.str() + "; running anyway because time.allow_unsafe_dt = true");
    else diag.error(line, key, m.str() + "; lower dt or the speeds, or set time.allow_unsafe_dt = true");
  }
  if (!diag.errors.empty()) throw SceneError(diag.errors);
  s.dt = ts.dt;
  out.warnings = diag.warnings;
  return out;
}

}  // namespace

LoadedScene load_scene_string(const std::string& text, const std::string& source_name) {
  Diagnostics diag;
  diag.file = source_name;
  toml::table doc;
  try {
    doc = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError({source_name + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": TOML syntax error: " + std::string(e.description())});
  }
  return parse_document(doc, source_name, diag);
}

LoadedScene load_scene_file(const std::string& path) {
  std::string text;
  if (!read_whole_file(path, text))
    throw SceneError({path + ": cannot open the scene file (" + std::string(std::strerror(errno)) + ")"});
  return load_scene_string(text, path);
}

}  // namespace sg
