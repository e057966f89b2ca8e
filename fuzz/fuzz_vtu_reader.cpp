// libFuzzer target: any bytes as a snapshot (.vtu), as `sandglass render` reads one. It is read or
// refused with std::runtime_error naming the file; anything else is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/io/vtu_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // read_vtu takes a path: the input goes to a file of this process.
  static const std::string path = "/tmp/sandglass_fuzz_" + std::to_string(getpid()) + ".vtu";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    double time = 0;
    sg::SnapshotExtras extras;  // the optional arrays too: free_fall and the field data
    sg::read_vtu(path, &time, &extras);
  } catch (const std::runtime_error&) {
    // refused with its reason
  }
  return 0;
}
