#include "core/scene/hopper_builder.h"
#include "core/scene/run_limits.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sg {

namespace {

int material_key(TomlReader& r, const std::string& key, const std::map<std::string, int>& materials,
                 const std::string& fallback) {
  const bool present = r.has(key);
  const std::string name = r.string(key, fallback);
  if (!present && fallback.empty()) {
    r.require(false, key, "missing; the name of a [[materials]] entry is required");
    return 0;
  }
  auto it = materials.find(name);
  if (it != materials.end()) return it->second;
  // An absent key that fell back to another key's name: that key reports the problem.
  if (!present) return 0;
  std::string known;
  for (const auto& [n, i] : materials) known += (known.empty() ? "\"" : ", \"") + n + "\"";
  r.require(false, key, "unknown material \"" + name + "\"; defined: " + (known.empty() ? std::string("none") : known));
  return 0;
}

void read_sizes(TomlReader& r, SizeDistribution& d) {
  const std::string kind = r.choice("distribution", "monodisperse", {"monodisperse", "uniform", "gaussian"});
  if (kind == "monodisperse") {
    d.kind = SizeDistribution::Kind::Monodisperse;
    d.diameter = r.required_number("diameter", "m");
    r.require(d.diameter > 0, "diameter", "must be > 0 m");
    return;
  }
  d.min_diameter = r.required_number("min_diameter", "m");
  d.max_diameter = r.required_number("max_diameter", "m");
  r.require(d.min_diameter > 0, "min_diameter", "must be > 0 m");
  r.require(d.max_diameter >= d.min_diameter, "max_diameter", "must be ≥ min_diameter");
  if (kind == "uniform") {
    d.kind = SizeDistribution::Kind::Uniform;
    return;
  }
  d.kind = SizeDistribution::Kind::Gaussian;
  d.mean_diameter = r.required_number("mean_diameter", "m");
  d.std_diameter = r.required_number("std_diameter", "m");
  r.require(d.std_diameter >= 0, "std_diameter", "must be ≥ 0 m");
  r.require(d.mean_diameter >= d.min_diameter && d.mean_diameter <= d.max_diameter, "mean_diameter",
            "must lie in [min_diameter, max_diameter]");
}

}  // namespace

double sample_diameter(const SizeDistribution& d, std::mt19937_64& rng) {
  switch (d.kind) {
    case SizeDistribution::Kind::Monodisperse: return d.diameter;
    case SizeDistribution::Kind::Uniform:
      return std::uniform_real_distribution<double>(d.min_diameter, d.max_diameter)(rng);
    case SizeDistribution::Kind::Gaussian: {
      if (d.std_diameter == 0) return d.mean_diameter;
      std::normal_distribution<double> n(d.mean_diameter, d.std_diameter);
      for (int i = 0; i < 1000; ++i) {  // truncated: redraw outside [min, max]
        const double v = n(rng);
        if (v >= d.min_diameter && v <= d.max_diameter) return v;
      }
      return d.mean_diameter;
    }
  }
  return d.largest();
}

int build_hopper_walls(const HopperSpec& h, std::vector<Wall<double>>& walls) {
  auto plane = [&](Vec3d point, Vec3d normal) {
    Wall<double> w;
    w.kind = WallKind::Plane;
    w.origin = point;
    w.normal = normal;
    w.material = h.wall_material;
    walls.push_back(w);
  };
  plane({-0.5 * h.width, 0, 0}, {1, 0, 0});
  plane({0.5 * h.width, 0, 0}, {-1, 0, 0});
  plane({0, 0, 0}, {0, 1, 0});
  plane({0, h.thickness, 0}, {0, -1, 0});
  Wall<double> bottom;
  bottom.kind = WallKind::Rectangle;
  bottom.origin = {0, 0.5 * h.thickness, 0};
  bottom.normal = {0, 0, 1};
  bottom.axis_u = {1, 0, 0};
  bottom.axis_v = {0, 1, 0};
  bottom.half_u = 0.5 * h.width;
  bottom.half_v = 0.5 * h.thickness;
  bottom.slot_half_width = 0.5 * h.outlet_width;
  bottom.slot_open = false;
  bottom.material = h.bottom_material;
  walls.push_back(bottom);
  return static_cast<int>(walls.size()) - 1;
}

int build_silo_walls(const HopperSpec& h, std::vector<Wall<double>>& walls) {
  Wall<double> side;
  side.kind = WallKind::Cylinder;
  side.origin = {0, 0, 0};
  side.normal = {0, 0, 1};
  side.axis_u = {1, 0, 0};
  side.half_u = 0.5 * h.width;
  side.material = h.wall_material;
  walls.push_back(side);
  Wall<double> bottom = side;
  bottom.kind = WallKind::Disc;
  bottom.axis_v = {0, 1, 0};
  bottom.slot_half_width = 0.5 * h.outlet_width;
  bottom.slot_open = false;
  bottom.material = h.bottom_material;
  walls.push_back(bottom);
  return static_cast<int>(walls.size()) - 1;
}

void rebuild_hopper_walls(Scene& s) {
  if (!s.hopper || s.outlet_wall < 0) throw std::invalid_argument("rebuild_hopper_walls: not a hopper or silo scene");
  std::vector<Wall<double>> fresh;
  const HopperSpec& h = *s.hopper;
  const int bottom = h.shape == HopperSpec::Shape::Cylinder ? build_silo_walls(h, fresh) : build_hopper_walls(h, fresh);
  // The hopper's walls end with the bottom: they are fresh.size() walls ending at outlet_wall.
  const int first = s.outlet_wall - bottom;
  if (first < 0 || s.outlet_wall >= static_cast<int>(s.walls.size()))
    throw std::invalid_argument("rebuild_hopper_walls: the scene's walls do not end with its hopper's");
  std::copy(fresh.begin(), fresh.end(), s.walls.begin() + first);
}

void set_outlet_width(Scene& s, double width) {
  s.hopper->outlet_width = width;
  s.walls.at(s.outlet_wall).slot_half_width = 0.5 * width;
}

bool refill_hopper(Scene& s, std::uint64_t seed, double& top_z) {
  if (!s.hopper) return false;
  std::vector<ExplicitGrain> grains;
  if (!rain_hopper_grains(*s.hopper, seed, grains, top_z)) return false;
  s.grains = std::move(grains);
  s.seed = seed;
  return true;
}

bool rain_hopper_grains(const HopperSpec& h, std::uint64_t seed, std::vector<ExplicitGrain>& grains, double& top_z) {
  const double dmax = h.sizes.largest();
  const double s = h.fill_spacing * dmax;
  const bool silo = h.shape == HopperSpec::Shape::Cylinder;
  const int nx = std::max(1, static_cast<int>(std::floor(h.width / s)));
  // A planar hopper (physics.dimensions = 2) gets one row, centred at y = W/2 without jitter.
  const int ny = h.planar ? 1 : std::max(1, static_cast<int>(std::floor(h.thickness / s)));
  // Lattice sites of one layer: the nx × ny grid, or for a silo the grid sites well inside the circle.
  // A staggered lattice shifts every other layer by half a spacing (where the walls leave room) and
  // stacks layers s/√2 apart, so that each grain sits in the hollow of those below (bcc, dense).
  const double x0 = -0.5 * (nx - 1) * s;
  const double y0 = silo ? x0 : 0.5 * h.thickness - 0.5 * (ny - 1) * s;
  const bool staggered = h.lattice == HopperSpec::Lattice::Staggered;
  auto layer_sites = [&](double dx, double dy) {
    std::vector<std::pair<double, double>> sites;
    for (int j = 0; j < ny + 1; ++j)
      for (int i = 0; i < nx + 1; ++i) {
        const double x = x0 + i * s + dx, y = y0 + j * s + dy;
        const bool inside = silo ? std::sqrt(x * x + y * y) <= 0.5 * h.width - s
                                 : (std::abs(x) <= 0.5 * h.width - 0.5 * s || nx == 1) &&
                                       ((y >= 0.5 * s - 1e-12 && y <= h.thickness - 0.5 * s + 1e-12) || ny == 1);
        if (inside && (i < nx || dx > 0) && (j < ny || dy > 0)) sites.emplace_back(x, y);
      }
    return sites;
  };
  const std::vector<std::pair<double, double>> even = layer_sites(0, 0);
  const std::vector<std::pair<double, double>> odd = staggered
                                                         ? layer_sites(nx > 1 ? 0.5 * s : 0.0, ny > 1 ? 0.5 * s : 0.0)
                                                         : even;
  if (even.empty() || odd.empty()) return top_z = h.height + s, false;
  const double dz = staggered ? s / std::sqrt(2.0) : s;
  const int pair = static_cast<int>(even.size() + odd.size());
  const int layers = 2 * (h.grain_count / pair) +
                     (h.grain_count % pair == 0 ? 0 : (h.grain_count % pair <= static_cast<int>(even.size()) ? 1 : 2));
  // Jitter of up to ±(s − dmax)/2 keeps neighbours apart while breaking the lattice's symmetry.
  const double jitter = 0.5 * (s - dmax) * (staggered ? 0.5 : 1.0);
  // Highest grain top the jitter allows.
  top_z = 0.5 * s + (layers - 1) * dz + jitter + 0.5 * dmax;
  if (top_z > h.height) return false;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-jitter, jitter);
  std::vector<ExplicitGrain> out;
  out.reserve(h.grain_count);
  for (int k = 0; static_cast<int>(out.size()) < h.grain_count; ++k)
    for (const auto& [x, y] : (k % 2 ? odd : even)) {
      if (static_cast<int>(out.size()) == h.grain_count) break;
      ExplicitGrain g;
      g.radius = 0.5 * sample_diameter(h.sizes, rng);
      // A single row or column is centred between its walls, which may be closer than s.
      const double jy = ny > 1 ? jit(rng) : 0.0;
      const double jx = nx > 1 ? jit(rng) : 0.0;
      g.position = {x + jx, y + jy, 0.5 * s + k * dz + jit(rng)};
      g.material = h.grain_material;
      out.push_back(g);
    }
  grains.insert(grains.end(), out.begin(), out.end());
  return true;
}

void read_hopper(TomlReader& top, Scene& s, const std::map<std::string, int>& materials, HopperSpec::Shape shape) {
  const bool silo = shape == HopperSpec::Shape::Cylinder;
  const std::string section = silo ? "silo" : "hopper";
  const toml::table* ht = top.table(section);
  const toml::table* gt = top.table("grains");
  if (!ht) top.require(false, section, "missing [" + section + "] table for a scene of type \"" + section + "\"");
  if (!gt) top.require(false, "grains", "missing [grains] table for a scene of type \"" + section + "\"");
  if (!ht || !gt) return;
  HopperSpec h;
  h.shape = shape;
  h.planar = s.dimensions == 2 && !silo;  // [physics] is read before [hopper]; a 2D silo is refused later
  TomlReader r(*ht, section, top.diagnostics());
  const std::string width_key = silo ? "diameter" : "width", outlet_key = silo ? "outlet_diameter" : "outlet_width";
  h.width = r.required_number(width_key, "m");
  h.thickness = silo ? h.width : r.required_number("thickness", "m");
  h.height = r.required_number("height", "m");
  h.outlet_width = r.required_number(outlet_key, "m");
  r.require(h.width > 0, width_key, "must be > 0 m");
  if (!silo) r.require(h.thickness > 0, "thickness", "must be > 0 m");
  r.require(h.height > 0, "height", "must be > 0 m");
  r.require(h.outlet_width > 0, outlet_key, "must be > 0 m");
  r.require(h.outlet_width < h.width, outlet_key, "must be smaller than " + section + "." + width_key);
  h.wall_material = material_key(r, "wall_material", materials, "");
  h.bottom_material = material_key(r, "bottom_material", materials, r.string("wall_material", ""));
  h.settle_time = r.number("settle_time", h.settle_time, "s");
  r.require(h.settle_time >= 0, "settle_time", "must be ≥ 0 s");
  h.fill_spacing = r.number("fill_spacing", h.fill_spacing, "largest diameters");
  // 1 is a touching lattice (no jitter): the dense start of the benchmark scenes.
  r.require(h.fill_spacing >= 1.0 && h.fill_spacing <= 3, "fill_spacing", "must be in [1, 3] diameters");
  const std::string lattice = r.choice("fill_lattice", "cubic", {"cubic", "staggered"});
  h.lattice = lattice == "staggered" ? HopperSpec::Lattice::Staggered : HopperSpec::Lattice::Cubic;
  const std::string discharge = r.choice("discharge", "recycle", {"recycle", "delete"});
  h.discharge = discharge == "delete" ? HopperSpec::Discharge::Delete : HopperSpec::Discharge::Recycle;
  const auto depth = r.optional_number("removal_depth", "m");
  r.finish();

  TomlReader g(*gt, "grains", top.diagnostics());
  const long long count = g.optional_integer("count").value_or(0);
  if (!g.has("count")) g.require(false, "count", "missing; the number of grains to pour in");
  g.require(g.has("count") == false || (count > 0 && count <= 200000000), "count", "must be in [1, 2e8]");
  h.grain_count = static_cast<int>(std::max(0LL, std::min(count, 200000000LL)));
  h.grain_material = material_key(g, "material", materials, "");
  read_sizes(g, h.sizes);
  g.finish();
  if (!top.diagnostics().errors.empty()) return;

  const Material& gm = s.materials[h.grain_material];
  if (gm.rigid || gm.density <= 0)
    g.require(false, "material", "material \"" + gm.name + "\" cannot be a grain material (rigid or no density)");
  const double dmax = h.sizes.largest();
  r.require(h.thickness >= dmax, "thickness", "must be at least the largest grain diameter");
  r.require(h.width >= 2 * dmax, width_key, "must be at least two grain diameters");
  h.removal_depth = depth.value_or(3.0 * dmax);
  // Grains fall this far below the outlet before they count as discharged: deeper than the hopper is
  // tall, the flow rate lags the outlet by seconds or never sees a grain (1e300 m).
  if (depth) {
    std::ostringstream m;
    m << "must be > 0 m and at most " << section << ".height (" << h.height
      << " m): grains falling this far below the outlet count as discharged (default 3 × the largest diameter)";
    r.require(*depth > 0 && *depth <= std::max(h.height, 3.0 * dmax), "removal_depth", m.str());
  }
  if (!top.diagnostics().errors.empty()) return;

  // Before the fill is made: its lattice and its grains must fit in memory.
  const double spacing = h.fill_spacing * dmax;
  const double sites = std::floor(h.width / spacing) * (h.planar ? 1.0 : std::floor(h.thickness / spacing));
  if (!(sites <= kMaxFillSitesPerLayer)) {
    std::ostringstream m;
    m << "the fill's lattice would have " << sites << " sites per layer (" << section
      << ".width / (fill_spacing × d) = " << h.width / spacing << "), more than " << kMaxFillSitesPerLayer
      << ": narrow the " << section << " or take larger grains";
    r.require(false, width_key, m.str());
    return;
  }
  const double need = h.grain_count * (sizeof(ExplicitGrain) + run_memory_bytes(1, 6));
  const double free = available_memory_bytes();
  if (free > 0 && need > free) {
    std::ostringstream m;
    m << h.grain_count << " grains need about " << need / (1u << 30)
      << " GiB (the fill and the run), and this machine has " << free / (1u << 30)
      << " GiB free: lower grains.count, or run where there is more memory";
    g.require(false, "count", m.str());
    return;
  }
  double top_z = 0;
  if (!rain_hopper_grains(h, s.seed, s.grains, top_z)) {
    std::ostringstream m;
    m << "grains.count = " << h.grain_count << " needs a rain column " << top_z << " m high at fill_spacing "
      << h.fill_spacing << "; raise " << section << ".height, widen the " << section << " or lower grains.count";
    r.require(false, "height", m.str());
    return;
  }
  s.outlet_wall = silo ? build_silo_walls(h, s.walls) : build_hopper_walls(h, s.walls);
  s.removal_below_z = -h.removal_depth;
  s.hopper = h;
}

}  // namespace sg
