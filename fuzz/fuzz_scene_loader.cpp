// libFuzzer target: any bytes as a scene file. A scene is either loaded or refused with SceneError
// (file:line: key: messages); anything else — a crash, a sanitizer report, another exception, a hang —
// is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/scene/scene_loader.h"
#include "core/scene/toml_reader.h"

// A valid scene may pour in millions of grains; beyond 256 MiB the loader refuses it as it would on a
// machine with that much free memory (core/scene/run_limits.h), so each input stays fast.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("SANDGLASS_MEMORY_LIMIT", "256M", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    sg::load_scene_string(text, "fuzz.toml");
  } catch (const sg::SceneError&) {
    // refused with its reasons: the expected outcome for most inputs
  }
  return 0;
}
