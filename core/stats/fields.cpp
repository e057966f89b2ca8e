#include "core/stats/fields.h"

#include <cmath>
#include <cstdio>

namespace sg {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double FieldGrid::cell_volume(int i) const {
  if (!axisymmetric) return cell * cell * thickness;
  const double r_in = u0 + i * cell, r_out = r_in + cell;
  return kPi * (r_out * r_out - r_in * r_in) * cell;  // annulus of height `cell`
}

FieldAccumulator::FieldAccumulator(const FieldGrid& grid, Vec3<double> gravity, std::vector<double> epsilons)
    : grid_(grid), gravity_(gravity), eps_(std::move(epsilons)) {
  sums_.resize(static_cast<std::size_t>(grid_.nu) * grid_.nz);
  for (auto& s : sums_) s.free_fall.assign(eps_.size(), 0.0);
}

void FieldAccumulator::add(const ParticleView& v) {
  const double g = std::sqrt(glm::dot(gravity_, gravity_));
  for (std::size_t p = 0; p < v.count; ++p) {
    const double u = grid_.axisymmetric ? std::hypot(v.x[p], v.y[p]) : v.x[p];
    const int i = static_cast<int>(std::floor((u - grid_.u0) / grid_.cell));
    const int k = static_cast<int>(std::floor((v.z[p] - grid_.z0) / grid_.cell));
    if (i < 0 || i >= grid_.nu || k < 0 || k >= grid_.nz) continue;
    Sums& s = sums_[static_cast<std::size_t>(k) * grid_.nu + i];
    // In r–z the horizontal velocity is the radial one.
    double vu = v.vx[p];
    if (grid_.axisymmetric) vu = u > 0 ? (v.x[p] * v.vx[p] + v.y[p] * v.vy[p]) / u : 0.0;
    s.n += 1;
    s.vx += vu;
    s.vz += v.vz[p];
    s.speed += std::sqrt(v.vx[p] * v.vx[p] + v.vy[p] * v.vy[p] + v.vz[p] * v.vz[p]);
    s.volume += 4.0 / 3.0 * kPi * v.radius[p] * v.radius[p] * v.radius[p];
    s.contacts += v.contacts[p];
    s.no_contact += v.contacts[p] == 0;
    const Vec3<double> a_minus_g = Vec3<double>{v.fx[p], v.fy[p], v.fz[p]} / v.mass[p] - gravity_;
    const double dev = std::sqrt(glm::dot(a_minus_g, a_minus_g));
    for (std::size_t e = 0; e < eps_.size(); ++e) s.free_fall[e] += dev < eps_[e] * g;
  }
  snapshots_ += 1;
}

CellAverages FieldAccumulator::cell(int i, int k) const {
  const Sums& s = sums_[static_cast<std::size_t>(k) * grid_.nu + i];
  CellAverages c;
  c.samples = s.n;
  c.snapshots = snapshots_;
  c.free_fall.assign(eps_.size(), 0.0);
  if (snapshots_ > 0) c.packing_fraction = s.volume / (grid_.cell_volume(i) * snapshots_);
  if (s.n == 0) return c;
  c.vx = s.vx / s.n, c.vz = s.vz / s.n, c.speed = s.speed / s.n;
  c.contacts = s.contacts / s.n;
  c.no_contact = s.no_contact / s.n;
  for (std::size_t e = 0; e < eps_.size(); ++e) c.free_fall[e] = s.free_fall[e] / s.n;
  return c;
}

std::string fields_csv(const FieldAccumulator& f) {
  const FieldGrid& g = f.grid();
  std::string out = std::string(g.axisymmetric ? "r_m" : "x_m") + ",z_m,samples,mean_" +
                    (g.axisymmetric ? "vr" : "vx") + "_m_s,mean_vz_m_s,mean_speed_m_s,packing_fraction,contacts_per_grain";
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
      std::snprintf(line, sizeof line, "%.6g,%.6g,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g", g.u_centre(i), g.z_centre(k), c.samples,
                    c.vx, c.vz, c.speed, c.packing_fraction, c.contacts);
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
