// Where the tests find the repository and the CLI binary: the paths compiled in, unless the
// environment overrides them (SANDGLASS_SOURCE_DIR, SANDGLASS_CLI) — as tools/gpu_check.sh does on the
// GPU machine, where the checkout lives elsewhere.
#pragma once

#include <cstdlib>
#include <string>

namespace sg::test {

inline std::string source_dir() {
  const char* env = std::getenv("SANDGLASS_SOURCE_DIR");
  return env && *env ? env : SANDGLASS_SOURCE_DIR;
}

inline std::string cli_path() {
  const char* env = std::getenv("SANDGLASS_CLI");
  return env && *env ? env : SANDGLASS_CLI;
}

}  // namespace sg::test
