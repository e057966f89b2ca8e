// The rule by which the pictures draw a grain as free-falling (frames, movies, the GUI and a snapshot's
// free_fall flag), written once for the host (pack_grain_instances, drawn_free_fall_flags) and the
// device (the CUDA backend's pack_instances kernel).
//
// A grain is drawn as free-falling when its acceleration is that of gravity, |a − g| < ε|g| (the
// statistics' test, a = F/m with F including gravity), and it moves at least drawn_free_fall_speed,
// ½ √(|g| d) for its diameter d: the speed of a fall from rest through d/8. A grain without contacts
// has a = g whether it falls or not — a rattler caged by its neighbours in the resting bed, a grain that
// lost its contacts for an instant — and by the test alone about half of a settled bed would be drawn
// falling. The grains below the arch fall at about √(2 |g| h), h of the order of the outlet width: many
// times faster. The statistics' free-fall fractions count every grain that passes the test
// (core/stats/fields.h); the rule is for pictures only.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/physics/hd.h"
#include "core/state/particle_state.h"

namespace sg {

// m/s, for |g| = gravity_norm (m/s²) and a grain of radius `radius` (m).
SG_HD double drawn_free_fall_speed(double gravity_norm, double radius) {
  return 0.5 * sqrt(2.0 * radius * gravity_norm);
}

// What GrainInstance::free_fall_deviation holds for a grain that does not move as a falling grain, or
// whose acceleration is unknown: no ε accepts it (a float, unlike infinity in every CUDA build).
constexpr double kNotFalling = 1e30;

// `deviation` (|a − g| / |g|) if the grain moves at least drawn_free_fall_speed, else kNotFalling.
// speed_squared: |v|², m²/s²; gravity_norm: |g| > 0, m/s².
SG_HD double drawn_free_fall_deviation(double deviation, double speed_squared, double radius, double gravity_norm) {
  const double slow = drawn_free_fall_speed(gravity_norm, radius);
  return speed_squared >= slow * slow ? deviation : kNotFalling;
}

// A snapshot's flags (SnapshotExtras::free_fall): 1 where the grain of the host view `v` is drawn as
// free-falling at `epsilon`; gravity in m/s². A grain of unknown mass is not. Throws std::runtime_error
// for a device view.
std::vector<std::uint8_t> drawn_free_fall_flags(const ParticleView& v, const glm::dvec3& gravity, double epsilon);

}  // namespace sg
