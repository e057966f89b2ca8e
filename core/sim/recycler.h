// Re-insertion of discharged grains at random free positions at the top of a hopper (recycling keeps
// the fill height, so the discharge reaches a steady state).
#pragma once

#include <random>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"

namespace sg {

// How deep below the highest grain top the layer passed to place_at_top must reach (m): the band and
// its obstacles lie above (surface − half a diameter).
inline double recycling_layer_depth(const HopperSpec& h) { return 1.5 * h.sizes.largest(); }

// New positions for the grains `movers` (backend indices, with their radii): inside the hopper's
// cross-section, in a band of a few diameters at the top of the hopper (or just above the pile when it
// reaches the top), not overlapping any other grain nor each other. `top` is the backend's top layer
// at recycling_layer_depth (movers in it are ignored). Deterministic for a given rng state.
std::vector<Vec3d> place_at_top(const TopLayer& top, const std::vector<std::size_t>& movers,
                                const std::vector<double>& mover_radius, const HopperSpec& h, std::mt19937_64& rng);

}  // namespace sg
