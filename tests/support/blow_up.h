// A run that must blow up, and the grain column the stability tests use: shared by the CPU and CUDA
// stability tests.
#pragma once

#include <cstdint>
#include <string>

#include "core/scene/scene.h"

namespace sg::test {

// A column of `n` glass grains (d = 4 mm) resting 1 mm apart above a rigid floor, with gravity, at
// dt = dt_fraction T_R, for 0.2 s (a particles scene).
Scene column(int n, double dt_fraction);

// Runs `s` (a scene whose dt cannot resolve its contacts, checked every `check_steps` steps) on
// `backend` to its end time and expects the run to stop with an InstabilityError that names the step
// and the grain, one check after the last good step, and a checkpoint (the last good state, `grains`
// grains) that passes every check of the scene's limits.
void expect_blow_up_keeps_a_healthy_state(Scene s, const std::string& backend, std::uint64_t check_steps,
                                          std::size_t grains);

}  // namespace sg::test
