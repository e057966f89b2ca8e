// Runs one impact scene (two grains, or one grain and the walls) step by step through the real backend
// and records what the Chung & Ooi benchmarks compare: deepest overlap, peak force, contact duration
// and the state once the grains have separated.
#pragma once

#include <string>

#include "core/scene/scene.h"
#include "core/state/particle_state.h"

namespace sg::test {

struct ImpactRecord {
  double max_overlap = 0;   // m
  double max_force = 0;     // N, largest |F| on grain 0 during contact
  double contact_time = 0;  // s, from the interpolated first to last overlap zero crossing
  bool separated = false;   // contact began and ended within the scene's end_time
  ParticleState after;      // a few steps after separation
};

// Path of a file in the repository (tests run from any folder).
std::string source_path(const std::string& relative);

// Load a scene file from the repository (throws on error).
Scene load_repo_scene(const std::string& relative);

// Step `scene` on the CPU backend (threads = 1) until the contact has closed again.
ImpactRecord run_impact(const Scene& scene, const std::string& backend = "cpu");

}  // namespace sg::test
