// Re-insertion of discharged grains at random free positions at the top of a hopper (recycling keeps
// the fill height, so the discharge reaches a steady state).
#pragma once

#include <random>
#include <vector>

#include "core/scene/scene.h"
#include "core/state/particle_state.h"

namespace sg {

// New positions for the grains `movers` (indices into v): inside the hopper's cross-section, in a band
// from 3 to 1 diameters below the top of the walls, not overlapping any other grain nor each other.
// Where the band is full (a pile that reaches the top), every 32 rejected tries move it up by a
// diameter, so a place is always found. Deterministic for a given rng state.
std::vector<Vec3d> place_at_top(const ParticleView& v, const std::vector<std::size_t>& movers,
                                const HopperSpec& h, std::mt19937_64& rng);

}  // namespace sg
