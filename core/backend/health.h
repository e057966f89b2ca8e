// The stability check a backend runs on its own state (Backend::check_health): the limits it is given
// and the report it returns. The per-grain checks are core/physics/stability.h; the driver that
// decides when to check and what a violation does is core/sim/health_monitor.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/neighbor/neighbor_list.h"
#include "core/physics/stability.h"
#include "core/physics/wall.h"
#include "core/state/particle_state.h"

namespace sg {

// What a healthy state stays within. Built from the scene by health_limits() (core/sim/health_monitor.h).
struct HealthLimits {
  Vec3<double> domain_lo{-1e300, -1e300, -1e300};  // bounding box of the domain incl. its margin, m
  Vec3<double> domain_hi{1e300, 1e300, 1e300};
  double max_speed = 1e300;             // m/s
  double max_overlap_fraction = 0.25;   // overlap / radius (grain–wall) or / smaller radius (grain–grain)
  std::vector<Wall<double>> walls;      // the walls as they are now (open slots open)
  Vec3<double> gravity{0, 0, 0};        // m/s², for the potential energy sum
};

// The first violation found (lowest grain index, then the order of HealthIssue) and the energy sums
// the system-level check needs. Backends fill everything but step and time.
struct HealthReport {
  HealthIssue issue = HealthIssue::None;
  std::int32_t grain_id = -1;   // stable id of the failing grain (−1: none, or a system-level issue)
  std::int32_t other_id = -1;   // grain–grain overlap: the partner's id; wall checks: the wall index
  double value = 0, limit = 0;  // what was measured and what was allowed (unit per HealthIssue)
  Vec3<double> position{0, 0, 0};  // centre of the failing grain, m
  std::uint64_t step = 0;       // set by the driver
  double time = 0;              // s, set by the driver

  double kinetic_energy = 0;    // Σ ½ m v² + ½ I ω², J
  double potential_energy = 0;  // Σ −m g·x (relative to the origin), J
  double total_mass = 0;        // Σ m, kg
  std::int32_t fastest_id = -1; // id of the fastest grain (lowest index among equals), named by
  double fastest_speed = 0;     // system-level violations; its |v|, m/s
  Vec3<double> fastest_position{0, 0, 0};  // m

  bool ok() const { return issue == HealthIssue::None; }
};

// "non-finite state" etc.: what was exceeded, for messages.
const char* health_issue_name(HealthIssue issue);

// One line naming step, time, grain, what was exceeded, the value and the limit.
std::string describe(const HealthReport& r);

// Run every check of core/physics/stability.h over the grains of host view `v`. `list` gives each
// grain's neighbours (indices into v); grains without a list entry are checked alone and against the
// walls. OpenMP over grains with `threads` threads.
HealthReport scan_health(const ParticleView& v, const NeighborList& list, const HealthLimits& limits, int threads);

}  // namespace sg
