// Text files compiled into the `sandglass` binary, so that `sandglass validate` works from an installed
// binary in any folder: every scene of assets/scenes/validation/ and tests/data/chung_ooi_reference.toml
// (the expected values and tolerances). apps/CMakeLists.txt lists them; embed_files.cmake generates
// the table.
#pragma once

#include <string>

namespace sg::app {

struct EmbeddedFile {
  const char* name;  // file name without its folder, e.g. "chung_ooi_1_glass.toml"
  const char* text;  // the whole file
};

// The content of the embedded file `name`, or nullptr when there is none.
const char* embedded_file(const std::string& name);

}  // namespace sg::app
