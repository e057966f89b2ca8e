// Every field of a loaded Scene as text, one "field = value" line each (numbers to the last bit), so
// that two scenes compare field by field and a difference names the field.
#pragma once

#include <map>
#include <string>

#include "core/scene/scene.h"

namespace sg::test {

// Field name → value; source_path is left out (it names where the text came from, not the scene).
std::map<std::string, std::string> scene_fingerprint(const Scene& s);

}  // namespace sg::test
