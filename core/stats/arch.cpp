#include "core/stats/arch.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace sg {

namespace {
double value_of(const CellAverages& c, FieldKind kind, int eps) {
  switch (kind) {
    case FieldKind::FreeFall: return c.free_fall[eps];
    case FieldKind::Contacts: return c.contacts;
    case FieldKind::VerticalVelocity: return c.vz;
    case FieldKind::HorizontalVelocity: return c.vx;
  }
  return 0.0;
}
}  // namespace

int epsilon_index(const FieldAccumulator& f, double epsilon) {
  for (std::size_t e = 0; e < f.epsilons().size(); ++e)
    if (f.epsilons()[e] == epsilon) return static_cast<int>(e);
  return 0;
}

Grid2D field_grid(const FieldAccumulator& f, FieldKind kind, int eps, double min_samples) {
  const FieldGrid& g = f.grid();
  Grid2D out;
  out.cell = g.cell;
  out.z0 = g.z0;
  out.nz = g.nz;
  const bool mirror = g.axisymmetric;
  out.nx = mirror ? 2 * g.nu : g.nu;
  out.x0 = mirror ? -g.nu * g.cell : g.u0;
  out.value.assign(static_cast<std::size_t>(out.nx) * out.nz, 0.0);
  out.valid.assign(out.value.size(), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nu; ++i) {
      const CellAverages c = f.cell(i, k);
      const double v = value_of(c, kind, eps);
      const char ok = c.samples >= min_samples;
      const int cols[2] = {mirror ? g.nu + i : i, mirror ? g.nu - 1 - i : -1};
      for (int side = 0; side < 2; ++side) {
        const int col = cols[side];
        if (col < 0) continue;
        // On the mirrored side (x = −r) an outward radial velocity points to −x.
        const double sign = side == 1 && kind == FieldKind::HorizontalVelocity ? -1.0 : 1.0;
        out.value[static_cast<std::size_t>(k) * out.nx + col] = sign * v;
        out.valid[static_cast<std::size_t>(k) * out.nx + col] = ok;
      }
    }
  return out;
}

namespace {
// Derivative of `g` at cell (i, k) along x (dx = 1) or z (dz = 1) from the valid neighbours; false if
// neither neighbour is valid.
bool derivative(const Grid2D& g, int i, int k, int dx, int dz, double& out) {
  const int ia = i - dx, ka = k - dz, ib = i + dx, kb = k + dz;
  const bool a = ia >= 0 && ka >= 0 && g.is_valid(ia, ka);
  const bool b = ib < g.nx && kb < g.nz && g.is_valid(ib, kb);
  if (a && b) out = (g.at(ib, kb) - g.at(ia, ka)) / (2 * g.cell);
  else if (b) out = (g.at(ib, kb) - g.at(i, k)) / g.cell;
  else if (a) out = (g.at(i, k) - g.at(ia, ka)) / g.cell;
  return a || b;
}
}  // namespace

Grid2D mean_flow_acceleration(const Grid2D& vx, const Grid2D& vz, double gravity) {
  if (vx.nx != vz.nx || vx.nz != vz.nz || vx.value.size() != vz.value.size())
    throw std::invalid_argument("mean_flow_acceleration: the v_x and v_z grids differ in shape");
  Grid2D out = vz;
  out.valid.assign(vz.value.size(), 0);
  for (int k = 0; k < vz.nz; ++k)
    for (int i = 0; i < vz.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(k) * vz.nx + i;
      double dvz_dx = 0, dvz_dz = 0;
      if (!vz.is_valid(i, k) || !vx.is_valid(i, k) || !derivative(vz, i, k, 1, 0, dvz_dx) ||
          !derivative(vz, i, k, 0, 1, dvz_dz)) {
        out.value[c] = 0.0;
        continue;
      }
      out.value[c] = -(vx.at(i, k) * dvz_dx + vz.at(i, k) * dvz_dz) / gravity;
      out.valid[c] = 1;
    }
  return out;
}

Grid2D mean_flow_acceleration(const FieldAccumulator& f, double min_samples, double gravity) {
  return mean_flow_acceleration(field_grid(f, FieldKind::HorizontalVelocity, 0, min_samples),
                                field_grid(f, FieldKind::VerticalVelocity, 0, min_samples), gravity);
}

std::vector<ArchResult> find_arches(const FieldAccumulator& f, const StatisticsSpec& spec, double half,
                                    double gravity) {
  std::vector<ArchResult> out;
  const int eps = epsilon_index(f, spec.epsilon);
  const struct {
    const char* name;
    FieldKind kind;
    double level;
  } defs[] = {{"free_fall", FieldKind::FreeFall, spec.level},
              {"contact_number", FieldKind::Contacts, spec.contact_level},
              {"velocity", FieldKind::VerticalVelocity, spec.acceleration_level}};
  for (const auto& d : defs) {
    ArchResult r;
    r.definition = d.name;
    r.level = d.level;
    const Grid2D grid = d.kind == FieldKind::VerticalVelocity ? mean_flow_acceleration(f, spec.min_samples, gravity)
                                                              : field_grid(f, d.kind, eps, spec.min_samples);
    r.arch = arch_spanning_outlet(iso_lines(grid, d.level), half, 0.0, grid.cell);
    r.height = r.arch ? height_at_centre(*r.arch) : std::numeric_limits<double>::quiet_NaN();
    out.push_back(r);
  }
  return out;
}

std::vector<ArchResult> free_fall_arches_by_epsilon(const FieldAccumulator& f, const StatisticsSpec& spec,
                                                    double half) {
  std::vector<ArchResult> out;
  char name[64];
  for (std::size_t e = 0; e < f.epsilons().size(); ++e) {
    ArchResult r;
    std::snprintf(name, sizeof name, "free_fall_eps_%g", f.epsilons()[e]);
    r.definition = name;
    r.level = spec.level;
    const Grid2D grid = field_grid(f, FieldKind::FreeFall, static_cast<int>(e), spec.min_samples);
    r.arch = arch_spanning_outlet(iso_lines(grid, spec.level), half, 0.0, grid.cell);
    r.height = r.arch ? height_at_centre(*r.arch) : std::numeric_limits<double>::quiet_NaN();
    out.push_back(r);
  }
  return out;
}

std::vector<ArchBandPoint> arch_band(const std::vector<Polyline>& arches, const std::vector<double>& xs) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<ArchBandPoint> out;
  std::vector<double> z;
  for (double x : xs) {
    z.clear();
    for (const Polyline& a : arches)
      if (const double h = height_at_centre(a, x); std::isfinite(h)) z.push_back(h);
    ArchBandPoint p;
    p.x = x;
    p.n = static_cast<int>(z.size());
    double sum = 0, ss = 0;
    for (double v : z) sum += v;
    p.mean_z = p.n ? sum / p.n : kNaN;
    for (double v : z) ss += (v - p.mean_z) * (v - p.mean_z);
    p.std_z = p.n >= 2 ? std::sqrt(ss / (p.n - 1)) : kNaN;
    out.push_back(p);
  }
  return out;
}

std::string arch_csv(const std::vector<ArchResult>& arches, double half) {
  std::string out = "definition,level,height_m,x_m,z_m\n";
  char line[160];
  for (const auto& a : arches) {
    if (!a.arch) {
      std::snprintf(line, sizeof line, "%s,%.6g,nan,nan,nan\n", a.definition.c_str(), a.level);
      out += line;
      continue;
    }
    for (const auto& p : a.arch->points) {
      std::snprintf(line, sizeof line, "%s,%.6g,%.6g,%.6g,%.6g\n", a.definition.c_str(), a.level, a.height, p.x, p.z);
      out += line;
    }
  }
  for (const auto& p : ideal_arch(half, 41).points) {
    std::snprintf(line, sizeof line, "ideal_semicircle,0,%.6g,%.6g,%.6g\n", half, p.x, p.z);
    out += line;
  }
  return out;
}

std::string centerline_csv(const FieldAccumulator& f, const StatisticsSpec& spec, double h, double gravity) {
  const FieldGrid& g = f.grid();
  const int i = g.centre_column();
  const int eps = epsilon_index(f, spec.epsilon);
  // v_z at the arch, interpolated between the cells around z = h.
  double v_arch = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k + 1 < g.nz && std::isfinite(h); ++k)
    if (g.z_centre(k) <= h && g.z_centre(k + 1) > h) {
      const double t = (h - g.z_centre(k)) / g.cell;
      v_arch = (1 - t) * f.cell(i, k).vz + t * f.cell(i, k + 1).vz;
    }
  // The mean flow's acceleration on the (mirrored) contour grid: column of the cell right of x = 0.
  const Grid2D accel = mean_flow_acceleration(f, spec.min_samples, gravity);
  const int ai = g.axisymmetric ? g.nu : i;
  std::string out =
      "z_m,samples,mean_vz_m_s,free_fall_fraction,mean_flow_acceleration_over_g,free_fall_prediction_vz_m_s\n";
  char line[192];
  for (int k = 0; k < g.nz; ++k) {
    const CellAverages c = f.cell(i, k);
    const double z = g.z_centre(k);
    double pred = std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(v_arch) && z < h) pred = -std::sqrt(v_arch * v_arch + 2 * gravity * (h - z));
    const double a = accel.is_valid(ai, k) ? accel.at(ai, k) : std::numeric_limits<double>::quiet_NaN();
    std::snprintf(line, sizeof line, "%.6g,%.0f,%.6g,%.6g,%.6g,%.6g\n", z, c.samples, c.vz, c.free_fall[eps], a, pred);
    out += line;
  }
  return out;
}

}  // namespace sg
