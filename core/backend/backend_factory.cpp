#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/backend/backend.h"
#include "core/backend/cpu/cpu_backend.h"
#ifdef SANDGLASS_WITH_CUDA
#include "core/backend/cuda/cuda_backend.h"
#endif

namespace sg {

void Backend::grains_below(double z, std::vector<std::size_t>& index, std::vector<double>& mass) {
  const ParticleView v = host_view();
  index.clear(), mass.clear();
  for (std::size_t i = 0; i < v.count; ++i)
    if (v.z[i] < z) index.push_back(i), mass.push_back(v.mass[i]);
}

void Backend::pack_instances(GrainInstance* dst, MemorySpace space, Vec3d gravity) {
  if (space != MemorySpace::Host)
    throw std::runtime_error(name() + " backend: cannot pack render records into device memory");
  pack_grain_instances(host_view(), gravity, dst);
}

std::string compute_device_description(const Backend& b) {
#ifdef SANDGLASS_WITH_CUDA
  if (b.name().rfind("cuda", 0) == 0) return cuda_device_name();
#endif
  std::ifstream info("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  int cores = 0;
  while (std::getline(info, line)) {
    if (line.rfind("model name", 0) == 0 && model == "unknown CPU") model = line.substr(line.find(':') + 2);
    if (line.rfind("processor", 0) == 0) ++cores;
  }
  (void)b;
  return model + ", " + std::to_string(cores) + " cores";
}

bool scene_is_frictionless(const Scene& s) {
  const std::size_t n = s.materials.size();
  std::vector<char> used(n, 0);
  for (const auto& g : s.grains) used[g.material] = 1;
  for (std::size_t a = 0; a < n; ++a) {
    if (!used[a]) continue;
    for (std::size_t b = 0; b < n; ++b)
      if (used[b] && s.pair_mu(static_cast<int>(a), static_cast<int>(b)) != 0.0) return false;
    for (const auto& w : s.walls)
      if (s.pair_mu(static_cast<int>(a), w.material) != 0.0) return false;
  }
  return true;
}

bool cuda_available(std::string* reason) {
#ifdef SANDGLASS_WITH_CUDA
  return cuda_device_usable(reason);
#else
  if (reason) *reason = "this build of Sandglass has no CUDA backend (nvcc was not found at configure time)";
  return false;
#endif
}

std::unique_ptr<Backend> make_backend(const std::string& kind, const Scene& scene, const BackendOptions& opt) {
  if (kind == "cpu") {
    if (!opt.precision.empty() && opt.precision != "double")
      throw std::runtime_error("--precision " + opt.precision + ": the CPU backend computes in double only");
    return std::make_unique<CpuBackend>(scene, opt);
  }
  if (kind == "cuda" || kind == "auto") {
    std::string why;
    if (cuda_available(&why)) {
#ifdef SANDGLASS_WITH_CUDA
      return make_cuda_backend(scene, opt);
#endif
    }
    if (kind == "cuda") throw std::runtime_error("--backend cuda: not available: " + why);
    BackendOptions cpu = opt;
    cpu.precision.clear();  // auto on a machine without a GPU: the CPU, in double
    return std::make_unique<CpuBackend>(scene, cpu);
  }
  throw std::runtime_error("unknown backend \"" + kind + "\"; one of cpu, cuda, auto");
}

}  // namespace sg
