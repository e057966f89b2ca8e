// The quasi-2D flat-bottomed hopper of Lin et al. (2014) as a scene type: reads [hopper] and [grains],
// builds its walls and rains its grains in on a jittered lattice above the closed outlet.
#pragma once

#include <map>
#include <random>
#include <string>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

// Read [hopper] (or [silo]) and [grains], append the walls to s.walls (setting s.outlet_wall) and the
// initial grains to s.grains.
void read_hopper(TomlReader& top, Scene& s, const std::map<std::string, int>& materials, HopperSpec::Shape shape);

// Walls of a hopper: side planes x = ±L/2, front/back planes y = 0 and y = W, and the bottom plate
// z = 0 with the outlet slot |x| < D0/2 (closed). Appends to walls; returns the bottom's index.
int build_hopper_walls(const HopperSpec& h, std::vector<Wall<double>>& walls);
// Walls of a silo: the cylinder of diameter `width` about the z axis and the bottom disc z = 0 with the
// round outlet of diameter D0 (closed). Appends to walls; returns the bottom's index.
int build_silo_walls(const HopperSpec& h, std::vector<Wall<double>>& walls);

// Replace the walls of s's hopper or silo (those build_hopper_walls or build_silo_walls appended, the
// bottom at s.outlet_wall) by the walls of s.hopper as it is now, e.g. after a change of its width or
// outlet; the outlet is closed, as at load. The walls keep their indices. Throws std::invalid_argument
// for a scene without a hopper.
void rebuild_hopper_walls(Scene& s);

// Draw one diameter from the distribution, m.
double sample_diameter(const SizeDistribution& d, std::mt19937_64& rng);

// Grains on a jittered lattice of spacing fill_spacing × largest diameter, filling the hopper from the
// bottom up. Returns false (grains untouched) if they do not fit below the hopper height.
bool rain_hopper_grains(const HopperSpec& h, std::uint64_t seed, std::vector<ExplicitGrain>& grains, double& top_z);

// Give s's hopper (or silo) an outlet `width` m wide: the spec and the outlet wall's slot together.
// The caller checks the width against the scene's rule (0 < width < hopper width).
void set_outlet_width(Scene& s, double width);

// Fill s's hopper again with seed `seed` (the lattice jitter and the size draws), replacing s.grains and
// setting s.seed, which also seeds the recycler's placement of discharged grains. Returns false (s
// untouched) if the fill does not fit below the hopper height; top_z is then the height it needs, m.
bool refill_hopper(Scene& s, std::uint64_t seed, double& top_z);

}  // namespace sg
