#include <stdexcept>

#include "core/backend/backend.h"
#include "core/backend/cpu/cpu_backend.h"

namespace sg {

bool cuda_available(std::string* reason) {
  if (reason) *reason = "this build of Sandglass has no CUDA backend yet";
  return false;
}

std::unique_ptr<Backend> make_backend(const std::string& kind, const Scene& scene, const BackendOptions& opt) {
  std::string why;
  if (kind == "cpu" || (kind == "auto" && !cuda_available(&why))) return std::make_unique<CpuBackend>(scene, opt);
  if (kind == "cuda" || kind == "auto") {
    cuda_available(&why);
    throw std::runtime_error("--backend cuda: not available: " + why);
  }
  throw std::runtime_error("unknown backend \"" + kind + "\"; one of cpu, cuda, auto");
}

}  // namespace sg
