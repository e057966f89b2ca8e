#include "support/paths.h"

#include <cstdlib>

namespace sg::test {

std::string source_dir() {
  const char* env = std::getenv("SANDGLASS_SOURCE_DIR");
  return env && *env ? env : SANDGLASS_SOURCE_DIR;
}

std::string cli_path() {
  const char* env = std::getenv("SANDGLASS_CLI");
  return env && *env ? env : SANDGLASS_CLI;
}

}  // namespace sg::test
