// Particle table as CSV, for scripts and spreadsheets: one row per grain, sorted by id so that two
// tables of the same run line up row by row even though the backend reorders grains.
#pragma once

#include <string>

#include "core/state/particle_state.h"

namespace sg {

// Writes `v` to `path` (atomically, through AtomicFile) with the header line
//   id,x,y,z,vx,vy,vz,wx,wy,wz,radius
// and one row per grain in increasing id order. SI units: m, m/s, rad/s. Numbers have 17
// significant digits, so strtod() gives back the exact doubles, and never a locale's decimal comma.
// `v` must be a host view; a device view, like an I/O failure, throws std::runtime_error.
void write_particles_csv(const std::string& path, const ParticleView& v);

}  // namespace sg
