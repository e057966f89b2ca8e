#include "core/stats/fields_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/io/text.h"

namespace sg {

namespace {

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string c;
  while (std::getline(in, c, ',')) out.push_back(c);
  return out;
}

// The sorted distinct values of `v` (equal within a thousandth of a cell, as %.6g prints them), and
// their spacing; throws when they are not evenly spaced.
std::vector<double> axis(std::vector<double> v, const std::string& what, const std::string& path) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > 1e-9 + 1e-6 * std::abs(x)) out.push_back(x);
  for (std::size_t i = 2; i < out.size(); ++i)
    if (std::abs((out[i] - out[i - 1]) - (out[1] - out[0])) > 1e-3 * (out[1] - out[0]))
      throw std::runtime_error(path + ": the cells' " + what + " are not evenly spaced (" +
                               printf_string("%g", out[i - 1]) + " then " + printf_string("%g", out[i]) +
                               "): not a fields.csv of a run");
  return out;
}

}  // namespace

Grid2D read_field_grid(const std::string& path, FieldKind kind, double epsilon, double min_samples) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the fields file");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty; expected the header of a fields.csv");
  const std::vector<std::string> header = cells_of(line);
  const bool radial = !header.empty() && header[0] == "r_m";
  const std::string wanted = kind == FieldKind::FreeFall   ? printf_string("free_fall_fraction_eps_%g", epsilon)
                             : kind == FieldKind::Contacts ? std::string("contacts_per_grain")
                             : kind == FieldKind::VerticalVelocity
                                 ? std::string("mean_vz_m_s")
                                 : std::string(radial ? "mean_vr_m_s" : "mean_vx_m_s");
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw std::runtime_error(path + ":1: no column \"" + name + "\" (the header has " +
                               std::to_string(header.size()) +
                               " columns; a fields.csv of a run has x_m or r_m, z_m, samples, ...)");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t cz = column("z_m"), cs = column("samples"), cv = column(wanted);
  struct Cell {
    double u, z, samples, value;
  };
  std::vector<Cell> cells;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> c = cells_of(line);
    double v[4];
    const std::size_t cols[4] = {0, cz, cs, cv};
    for (int k = 0; k < 4; ++k)
      if (cols[k] >= c.size() || !finite_number(c[cols[k]], v[k]))
        throw std::runtime_error(path + ":" + std::to_string(n) + ": " + header[cols[k]] + ": \"" +
                                 (cols[k] < c.size() ? c[cols[k]] : std::string()) + "\" is not a number");
    cells.push_back({v[0], v[1], v[2], v[3]});
  }
  if (cells.empty()) throw std::runtime_error(path + ": no cells below the header");
  std::vector<double> us, zs;
  for (const Cell& c : cells) us.push_back(c.u), zs.push_back(c.z);
  const std::vector<double> u = axis(us, radial ? "r" : "x", path), z = axis(zs, "z", path);
  const double cell = u.size() > 1 ? u[1] - u[0] : (z.size() > 1 ? z[1] - z[0] : 1.0);
  const int nu = static_cast<int>(u.size());
  Grid2D g;
  g.cell = cell, g.nz = static_cast<int>(z.size()), g.z0 = z[0] - 0.5 * cell;
  g.nx = radial ? 2 * nu : nu;
  g.x0 = radial ? -(u.back() + 0.5 * cell) : u[0] - 0.5 * cell;
  g.value.assign(static_cast<std::size_t>(g.nx) * g.nz, 0.0);
  g.valid.assign(g.value.size(), 0);
  for (const Cell& c : cells) {
    const int i = static_cast<int>(std::lround((c.u - u[0]) / cell)),
              k = static_cast<int>(std::lround((c.z - z[0]) / cell));
    const int cols[2] = {radial ? nu + i : i, radial ? nu - 1 - i : -1};
    for (int side = 0; side < 2; ++side) {
      if (cols[side] < 0) continue;
      const double sign = side == 1 && kind == FieldKind::HorizontalVelocity ? -1.0 : 1.0;  // −x on the mirror
      const std::size_t at = static_cast<std::size_t>(k) * g.nx + cols[side];
      g.value[at] = sign * c.value;
      g.valid[at] = c.samples >= min_samples;
    }
  }
  return g;
}

}  // namespace sg
