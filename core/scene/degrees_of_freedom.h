// The check of [physics] rotation and dimensions against the scene's grains and walls.
//
// rotation = false: grains never spin, so every initial angular velocity must be 0.
// dimensions = 2: every grain moves in one plane y = y0 with x, z and ω_y free. That holds exactly
// (bit for bit, even under the general 3D force loop) when every force stays in the plane: all grains
// share y0, start with v_y = 0 and spin only about y, gravity has no y part, and every wall a grain can
// touch acts in the plane — a plane or rectangle whose normal is ⟂ y (a rectangle also reaching across
// y0 along an axis ±y), a cylinder whose axis is ±y — while walls facing ±y (the front and back of a
// hopper) stay more than a radius away from y0. Silos are 3D.
#pragma once

#include <toml++/toml.h>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

// Adds an error to `diag` (at the line of physics.rotation / physics.dimensions) for each problem.
void check_degrees_of_freedom(const toml::table& doc, const Scene& s, Diagnostics& diag);

}  // namespace sg
