// Re-insertion of discharged grains at random free positions at the top of a hopper (recycling keeps
// the fill height, so the discharge reaches a steady state).
#pragma once

#include <random>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"

namespace sg {

// The grains recycling must know of: those whose top (z + r) reaches above this level, m (the band and
// its obstacles lie above it).
inline double recycling_obstacle_level(const HopperSpec& h) { return h.height - 4.0 * h.sizes.largest(); }

// New positions for the grains `movers` (backend indices, with their radii): inside the hopper's
// cross-section, in a band from 3 to 1 diameters below the top of the walls, not overlapping any other
// grain nor each other. Where the band is full (a pile that reaches the top), every 32 rejected tries
// move it up by a diameter, so a place is always found. `top` holds the grains reaching above
// recycling_obstacle_level (movers in it are ignored). Deterministic for a given rng state.
std::vector<Vec3d> place_at_top(const TopLayer& top, const std::vector<std::size_t>& movers,
                                const std::vector<double>& mover_radius, const HopperSpec& h, std::mt19937_64& rng);

}  // namespace sg
