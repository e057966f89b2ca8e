// Comparisons of two backends' states, for the tests of the specialised loops and of CPU against CUDA.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "core/sim/simulation.h"
#include "core/state/particle_state.h"

namespace sg::test {

// Largest distance between the same grain (by id) in two states, in units of the grain's diameter.
double max_position_difference(const ParticleView& a, const ParticleView& b);

// Equal positions, velocities and spins grain by grain, in index order (±0 count as equal: two loops
// may differ at most in the sign of a zero). The failure names the first field and grain that differ.
::testing::AssertionResult same_values(const ParticleView& a, const ParticleView& b);

// The same bits in every field of every grain (positions, velocities, spins, forces, radii, masses, ids,
// contacts); failures name `label` (a replica's number) and the field.
void expect_same_bits(const ParticleView& a, const ParticleView& b, int label);
// The same rows, bit for bit.
void expect_same_series(const std::vector<TimeSeriesRow>& a, const std::vector<TimeSeriesRow>& b, int label);

// Largest |ω_x| + |ω_y| + |ω_z| of any grain, rad/s.
double max_spin(const ParticleView& v);

}  // namespace sg::test
