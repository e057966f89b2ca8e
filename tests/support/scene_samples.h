// Valid scene texts that the scene tests edit, and the helpers that edit and load them.
//
// The error tests find each expected line from the edited text itself, so the texts may change as long as
// they stay valid (SceneErrors.BaseScenesAreValid checks that they do).
//
// [SECTION] Valid scenes
// [SECTION] Editing a scene text
// [SECTION] Loading
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace sg::test {

// [SECTION] Valid scenes -----------------------------------------------------------------------------

// A hopper of 60 glass grains (d = 4 mm) in perspex walls, L = 40 mm, W = 12 mm, H = 0.1 m, D0 = 12 mm
// (loads in well under a millisecond): its [scene] table from scene.type on, and every table after.
inline const std::string kHopperFromType = R"(type = "hopper"
seed = 7

[time]
dt_fraction = 0.1
end_time = 0.5

[[materials]]
name = "glass"
youngs_modulus = 5.0e7
poisson_ratio = 0.3
density = 2500.0
restitution = 0.5
friction = 0.5

[[materials]]
name = "perspex"
rigid = true
restitution = 0.6
friction = 0.3

[hopper]
width = 0.04
thickness = 0.012
height = 0.1
outlet_width = 0.012
wall_material = "perspex"

[grains]
count = 60
material = "glass"
diameter = 0.004
)";

// The hopper as a complete scene headed by a comment line and named by scene.name = "tiny_hopper".
inline const std::string kNamedHopper = "# tiny hopper\n[scene]\nname = \"tiny_hopper\"\n" + kHopperFromType;

// The hopper as a complete scene without the comment line or scene.name (the scene takes the name of its
// file), opening with a blank line.
inline const std::string kUnnamedHopper = "\n[scene]\n" + kHopperFromType;

// A valid particles scene: two steel grains above a rigid floor.
inline const std::string kParticles = R"(# two grains
[scene]
name = "two_grains"
type = "particles"

[time]
dt = 5e-7
end_time = 0.01

[physics]
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0
restitution = 0.9
friction = 0.3

[[materials]]
name = "floor"
rigid = true
restitution = 0.9
friction = 0.3

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "floor"

[[particles]]
position = [0.0, 0.0, 0.01]
radius = 0.005
material = "steel"

[[particles]]
position = [0.02, 0.0, 0.01]
radius = 0.005
material = "steel"
)";

// The plane wall of kParticles, and a rectangle with a slot to put in its place.
inline const std::string kPlaneWall = R"([[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "floor")";
inline const std::string kRectangleWall = R"([[walls]]
type = "rectangle"
center = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
axis_u = [1.0, 0.0, 0.0]
size_u = 0.1
size_v = 0.05
slot_width = 0.01
material = "floor")";

// A particles scene of one steel grain with only the required keys: everything else takes its default.
inline const std::string kMinimalParticles = R"(
[scene]
type = "particles"

[time]
dt = 1e-6
end_time = 0.01

[[materials]]
name = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0

[[particles]]
position = [0.0, 0.0, 0.01]
radius = 0.005
material = "steel"
)";

// [SECTION] Editing a scene text ---------------------------------------------------------------------

// `base` with `from`, which must occur exactly once, replaced by `to` (else std::logic_error).
std::string edited(const std::string& base, const std::string& from, const std::string& to);

// 1-based line of the one line containing `marker` (else std::logic_error).
int line_of(const std::string& text, const std::string& marker);

// The hopper of kNamedHopper made for the study tests: walls 0.2 m high (a bed 2.5 D0 deep at D0 = 4 d
// needs 344 grains), settling for 0.25 s, the fields from 0.1 s after the opening, dt = 0.2 T_R; with
// `grains` grains and hopper.outlet_width = `outlet` (as written in the file).
std::string study_hopper(int grains = 60, const std::string& outlet = "0.012");

// study_hopper() opening at 0.1 s, its fields from 0.05 s later: a study of it needs only --time 0.16,
// for the tests of what the study does with its folder and its checkpoints, not of its statistics.
std::string early_study_hopper();

// [SECTION] Loading ----------------------------------------------------------------------------------

// The file name the error tests load their texts as; their messages start "bad.toml:<line>: ".
constexpr const char* kFile = "bad.toml";

// The scene of `text`; a refusal is rethrown as std::runtime_error listing the errors.
Scene load(const std::string& text, const std::string& name = "scene.toml");

// The load of `text` as kFile succeeds; returns its warnings.
std::vector<std::string> loads(const std::string& text);

// The errors of loading `text` as kFile; empty if it loaded.
std::vector<std::string> load_errors(const std::string& text);

// `messages` one per indented line, or "(none)", for a failure message.
std::string listed(const std::vector<std::string>& messages);

// Loading `text` throws SceneError, and one of its errors starts "bad.toml:<line>: <key>: " and
// contains every fragment of `says`.
::testing::AssertionResult rejected(const std::string& text, int line, const std::string& key,
                                    const std::vector<std::string>& says);

}  // namespace sg::test
