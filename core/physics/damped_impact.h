// How deep a damped Hertz impact goes: what the time step's stability limit with damping needs
// (core/scene/time_step.h). Host only; computed by the dimensionless impact of restitution.cpp.
#pragma once

#include "core/physics/restitution.h"

namespace sg {

// The deepest overlap of an impact with damping β under the law, as a fraction of the elastic one
// (hertz_max_overlap, timestep.h): 1 for β = 0, smaller the more the dashpot brakes. Cached per β.
double damped_overlap_ratio(double beta, NormalForceModel model);

}  // namespace sg
