// Runs of one scene with statistics and the stability checks switched on and off, for the tests that
// these switches (and so the output schedule they set: each is a point where an advance() call ends)
// leave the trajectory bit for bit as it is.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/scene/scene.h"

namespace sg::test {

// Runs `s` (a hopper scene) to its end time through the Simulation driver four times — all on, statistics
// off, stability off, both off — and compares the final states with the first, grain by grain.
::testing::AssertionResult switches_leave_the_trajectory_alone(Scene s, const std::string& backend,
                                                                const std::string& precision = "");

}  // namespace sg::test
