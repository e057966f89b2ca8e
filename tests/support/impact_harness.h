// Test helpers for the impact benchmarks: repository paths and scenes. The impact runner itself is
// core/sim/impact_run.h (also used by `sandglass validate`); it is re-exported here for the tests
// that name it sg::test::run_impact.
#pragma once

#include <string>

#include "core/scene/scene.h"
#include "core/sim/impact_run.h"

namespace sg::test {

using sg::ImpactRecord;
using sg::run_impact;

// Path of a file in the repository (tests run from any folder; support/paths.h says where it is).
std::string source_path(const std::string& relative);

// Load a scene file from the repository (throws on error).
Scene load_repo_scene(const std::string& relative);

}  // namespace sg::test
