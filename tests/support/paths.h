// Where the tests find the repository and the CLI binary: the paths compiled into paths.cpp (the one
// test source that carries them, so that the other objects do not depend on where the checkout is),
// unless the environment overrides them (SANDGLASS_SOURCE_DIR, SANDGLASS_CLI) — as tools/gpu_check.sh
// does on the GPU machine, where the checkout lives elsewhere.
#pragma once

#include <string>

namespace sg::test {

std::string source_dir();  // the repository's root
std::string cli_path();    // the sandglass binary

}  // namespace sg::test
