// Runs one impact scene (two grains, or one grain and the walls) step by step through a real backend
// and records what the Chung & Ooi (2011) impact benchmarks compare: the deepest overlap, the peak
// force, the contact duration and the state once the grains have separated. Used by
// `sandglass validate` and by the test suite.
#pragma once

#include <cstdint>
#include <string>

#include "core/backend/backend.h"
#include "core/scene/scene.h"
#include "core/state/particle_state.h"

namespace sg {

struct ImpactRecord {
  double max_overlap = 0;   // deepest overlap during the contact, m
  double max_force = 0;     // largest |F| on grain 0 during the contact, N
  double contact_time = 0;  // from the interpolated first to the last zero crossing of the overlap, s
  bool separated = false;   // the contact began and ended within the scene's end_time
  ParticleState after;      // positions, velocities, spins, radii and masses a few steps after separation
                            // (empty unless `separated`); torques are not copied
  std::uint64_t steps = 0;  // steps run
  std::size_t grains = 0;   // grains in the scene (for particle-steps/s)
};

// Step `scene` until its one contact has closed again, or until scene.end_time. The contact is
// grain 0 with grain 1 when the scene has two or more grains, else grain 0 with the nearest wall.
// `backend` is any kind make_backend() accepts ("cpu", "cuda", "auto"); throws what it throws.
ImpactRecord run_impact(const Scene& scene, const std::string& backend, const BackendOptions& options);

// The same with one CPU thread (an impact of two grains gains nothing from more).
ImpactRecord run_impact(const Scene& scene, const std::string& backend = "cpu");

}  // namespace sg
