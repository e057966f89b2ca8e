// Re-insertion of discharged grains at random free positions at the top of a hopper (recycling keeps
// the fill height, so the discharge reaches a steady state).
#pragma once

#include <random>
#include <vector>

#include "core/scene/scene.h"
#include "core/state/particle_state.h"

namespace sg {

// New positions for the grains `movers` (indices into v): inside the hopper's cross-section, in a band
// of a few diameters at the top of the hopper (or just above the pile when it reaches the top), not
// overlapping any other grain nor each other. Deterministic for a given rng state.
std::vector<Vec3d> place_at_top(const ParticleView& v, const std::vector<std::size_t>& movers,
                                const HopperSpec& h, std::mt19937_64& rng);

}  // namespace sg
