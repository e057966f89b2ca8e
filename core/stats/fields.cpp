#include "core/stats/fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/physics/sphere.h"

namespace sg {

double FieldGrid::cell_volume(int i) const {
  if (!axisymmetric) return cell * cell * thickness;
  const double r_in = u0 + i * cell, r_out = r_in + cell;
  return kPi * (r_out * r_out - r_in * r_in) * cell;  // annulus of height `cell`
}

int FieldGrid::centre_column() const {
  if (axisymmetric) return 0;
  return std::min(nu - 1, std::max(0, static_cast<int>(std::floor(-u0 / cell))));
}

FieldAccumulator::FieldAccumulator(const FieldGrid& grid, Vec3<double> gravity, std::vector<double> epsilons)
    : grid_(grid), gravity_(gravity), eps_(std::move(epsilons)) {
  sums_.assign(static_cast<std::size_t>(grid_.nu) * grid_.nz * sums_per_cell(), 0.0);
}

void FieldAccumulator::add(const ParticleView& v) {
  const double g = std::sqrt(glm::dot(gravity_, gravity_));
  const FieldGridParams grid = grid_.params();
  const std::size_t stride = static_cast<std::size_t>(sums_per_cell());
  for (std::size_t p = 0; p < v.count; ++p) {
    const GrainSample s{v.x[p],  v.y[p],  v.z[p],  v.vx[p],   v.vy[p],     v.vz[p],
                        v.fx[p], v.fy[p], v.fz[p], v.mass[p], v.radius[p], v.contacts[p]};
    double vu = 0, one[kFieldSumsFixed];
    const int c = field_cell(grid, s, &vu);
    if (c < 0) continue;
    double* sum = sums_.data() + static_cast<std::size_t>(c) * stride;
    field_sums_of(s, vu, one);
    for (int q = 0; q < kFieldSumsFixed; ++q) sum[q] += one[q];
    const double dev = free_fall_deviation(s, gravity_, g);
    for (std::size_t e = 0; e < eps_.size(); ++e) sum[kFieldSumsFixed + e] += dev < eps_[e];
  }
  snapshots_ += 1;
}

void FieldAccumulator::add_sums(const std::vector<double>& cell_sums, double snapshots) {
  if (cell_sums.size() != sums_.size())
    throw std::invalid_argument("FieldAccumulator::add_sums: " + std::to_string(cell_sums.size()) +
                                " values for a grid of " + std::to_string(sums_.size()));
  for (std::size_t q = 0; q < sums_.size(); ++q) sums_[q] += cell_sums[q];
  snapshots_ += snapshots;
}

void FieldAccumulator::restore(std::vector<double> sums, double snapshots) {
  if (sums.size() != sums_.size())
    throw std::invalid_argument("FieldAccumulator::restore: " + std::to_string(sums.size()) + " values for a grid of " +
                                std::to_string(sums_.size()));
  sums_ = std::move(sums);
  snapshots_ = snapshots;
}

CellAverages FieldAccumulator::cell(int i, int k) const {
  const double* s = sums_.data() + (static_cast<std::size_t>(k) * grid_.nu + i) * sums_per_cell();
  const double n = s[kSumGrains];
  CellAverages c;
  c.samples = n;
  c.snapshots = snapshots_;
  c.free_fall.assign(eps_.size(), 0.0);
  if (snapshots_ > 0) c.packing_fraction = s[kSumVolume] / (grid_.cell_volume(i) * snapshots_);
  if (n == 0) return c;
  c.vx = s[kSumVu] / n, c.vz = s[kSumVz] / n, c.speed = s[kSumSpeed] / n;
  c.contacts = s[kSumContacts] / n;
  c.no_contact = s[kSumNoContact] / n;
  for (std::size_t e = 0; e < eps_.size(); ++e) c.free_fall[e] = s[kFieldSumsFixed + e] / n;
  return c;
}

std::string fields_csv(const FieldAccumulator& f) {
  const FieldGrid& g = f.grid();
  std::string out = std::string(g.axisymmetric ? "r_m" : "x_m") + ",z_m,samples,mean_" +
                    (g.axisymmetric ? "vr" : "vx") +
                    "_m_s,mean_vz_m_s,mean_speed_m_s,packing_fraction,contacts_per_grain";
  char buf[64];
  for (double e : f.epsilons()) {
    std::snprintf(buf, sizeof buf, ",free_fall_fraction_eps_%g", e);
    out += buf;
  }
  out += ",no_contact_fraction\n";
  char line[128];
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nu; ++i) {
      const CellAverages c = f.cell(i, k);
      std::snprintf(line, sizeof line, "%.6g,%.6g,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g", g.u_centre(i), g.z_centre(k),
                    c.samples, c.vx, c.vz, c.speed, c.packing_fraction, c.contacts);
      out += line;
      for (double ff : c.free_fall) {
        std::snprintf(line, sizeof line, ",%.6g", ff);
        out += line;
      }
      std::snprintf(line, sizeof line, ",%.6g\n", c.no_contact);
      out += line;
    }
  return out;
}

}  // namespace sg
