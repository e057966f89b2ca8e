// What the renderer needs of one grain, packed by the backend (on the device for CUDA, so that a
// frame needs no host copy): 32 bytes, float, in the backend's current grain order.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "core/state/particle_state.h"

namespace sg {

struct GrainInstance {
  float x, y, z;      // centre, m
  float radius;       // m
  float vx, vy, vz;   // velocity, m/s
  // |a − g| / |g| with a = F/m the grain's acceleration at the last force evaluation (F includes
  // gravity) of a grain that moves at least drawn_free_fall_speed, kNotFalling for a slower one
  // (core/state/drawn_free_fall.h): a picture draws the grain as free-falling where this is < ε.
  float free_fall_deviation;
};
static_assert(sizeof(GrainInstance) == 32, "GrainInstance is uploaded as a 32-byte vertex attribute record");

// Packs the grains of a host view into `dst` (view.count records, the free fall by the rule of
// drawn_free_fall.h); gravity in m/s². A grain of unknown mass (a snapshot read back from a .vtu file
// carries no mass or force) gets free_fall_deviation = +∞: never drawn as free-falling. Throws
// std::runtime_error for a device view.
void pack_grain_instances(const ParticleView& view, const glm::dvec3& gravity, GrainInstance* dst);

}  // namespace sg
