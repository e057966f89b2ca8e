#include "core/backend/health.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/physics/sphere.h"

namespace sg {

namespace {

// Every per-grain check of grain i (check_grain), with the neighbours of `list` when it has them.
GrainVerdict<double> check_one(const ParticleView& v, const NeighborList& list, const HealthLimits& lim,
                               std::int64_t i) {
  const bool listed = list.offset.size() == v.count + 1;
  const std::int64_t first = listed ? list.row_begin(i) : 0;
  const int partners = listed ? list.row_count(i) : 0;
  return check_grain(Vec3<double>{v.x[i], v.y[i], v.z[i]}, Vec3<double>{v.vx[i], v.vy[i], v.vz[i]},
                     Vec3<double>{v.wx[i], v.wy[i], v.wz[i]}, v.radius[i], lim.domain_lo, lim.domain_hi, lim.max_speed,
                     lim.walls.data(), static_cast<int>(lim.walls.size()), lim.max_overlap_fraction, partners,
                     [&](int k, Vec3<double>& xj, double& rj, int& j) {
                       j = list.partner[first + k];
                       xj = Vec3<double>{v.x[j], v.y[j], v.z[j]};
                       rj = v.radius[j];
                     });
}

}  // namespace

const char* health_issue_name(HealthIssue issue) {
  switch (issue) {
    case HealthIssue::None: return "healthy";
    case HealthIssue::NonFinite: return "non-finite state (NaN or Inf in position, velocity or spin)";
    case HealthIssue::OutsideDomain: return "grain outside the domain";
    case HealthIssue::TooFast:
      return "speed beyond the fastest fall the domain allows (or half the smallest radius per step)";
    case HealthIssue::InsideWall: return "grain centre inside a wall";
    case HealthIssue::WallOverlap: return "grain-wall overlap beyond the limit";
    case HealthIssue::GrainOverlap: return "grain-grain overlap beyond the limit";
    case HealthIssue::EnergyGrowth: return "energy growing without a source";
  }
  return "unknown";
}

std::string describe(const HealthReport& r) {
  char buf[512];
  const char* unit = "";
  switch (r.issue) {
    case HealthIssue::OutsideDomain:
    case HealthIssue::InsideWall: unit = " m"; break;
    case HealthIssue::TooFast: unit = " m/s"; break;
    case HealthIssue::WallOverlap:
    case HealthIssue::GrainOverlap: unit = " of the radius"; break;
    case HealthIssue::EnergyGrowth: unit = " J"; break;
    default: break;
  }
  int n = std::snprintf(buf, sizeof buf, "step %llu, t = %.9g s: %s", static_cast<unsigned long long>(r.step), r.time,
                        health_issue_name(r.issue));
  if (r.grain_id >= 0)
    n += std::snprintf(buf + n, sizeof buf - n, ", %sgrain id %d at (%.6g, %.6g, %.6g) m",
                       r.issue == HealthIssue::EnergyGrowth ? "fastest " : "", r.grain_id, r.position.x, r.position.y,
                       r.position.z);
  if (r.issue == HealthIssue::GrainOverlap)
    n += std::snprintf(buf + n, sizeof buf - n, " with grain id %d", r.other_id);
  if (r.issue == HealthIssue::WallOverlap || r.issue == HealthIssue::InsideWall)
    n += std::snprintf(buf + n, sizeof buf - n, " with wall %d", r.other_id);
  if (r.issue != HealthIssue::NonFinite && r.issue != HealthIssue::None)
    std::snprintf(buf + n, sizeof buf - n, ": %.6g%s, limit %.6g%s", r.value, unit, r.limit, unit);
  return buf;
}

HealthReport scan_health(const ParticleView& v, const NeighborList& list, const HealthLimits& lim, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(v.count);
  std::int64_t first_bad = n;
  double kinetic = 0, potential = 0, mass = 0, max_v2 = 0;
  const Vec3<double> g = lim.gravity;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : first_bad) \
    reduction(+ : kinetic, potential, mass) reduction(max : max_v2)
  for (std::int64_t i = 0; i < n; ++i) {
    const double m = v.mass[i], r = v.radius[i];
    const double v2 = v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i];
    const double w2 = v.wx[i] * v.wx[i] + v.wy[i] * v.wy[i] + v.wz[i] * v.wz[i];
    kinetic += translational_kinetic_energy(m, v2) + rotational_kinetic_energy(m, r, w2);
    potential -= m * (g.x * v.x[i] + g.y * v.y[i] + g.z * v.z[i]);
    mass += m;
    max_v2 = std::max(max_v2, v2);
    if (i < first_bad && !check_one(v, list, lim, i).ok()) first_bad = std::min(first_bad, i);
  }
  HealthReport rep;
  rep.kinetic_energy = kinetic, rep.potential_energy = potential, rep.total_mass = mass;
  for (std::int64_t i = 0; i < n; ++i)
    if (v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i] == max_v2) {
      rep.fastest_id = v.id[i], rep.fastest_speed = std::sqrt(max_v2);
      rep.fastest_position = Vec3<double>{v.x[i], v.y[i], v.z[i]};
      break;
    }
  if (first_bad == n) return rep;
  const GrainVerdict<double> bad = check_one(v, list, lim, first_bad);
  rep.issue = bad.issue;
  rep.grain_id = v.id[first_bad];
  rep.value = bad.value, rep.limit = bad.limit;
  rep.position = Vec3<double>{v.x[first_bad], v.y[first_bad], v.z[first_bad]};
  if (bad.issue == HealthIssue::GrainOverlap) rep.other_id = v.id[bad.other];
  else rep.other_id = bad.other;
  return rep;
}

}  // namespace sg
