#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/backend/backend.h"
#include "core/backend/backend_choice.h"
#include "core/backend/cpu/cpu_backend.h"
#include "core/physics/sphere.h"
#ifdef SANDGLASS_WITH_CUDA
#include "core/backend/cuda/cuda_backend.h"
#endif

namespace sg {

GrainSelection Backend::grains_below(double z) {
  const ParticleView v = host_view();
  GrainSelection s;
  for (std::size_t i = 0; i < v.count; ++i) {
    if (!(v.z[i] < z)) continue;
    s.index.push_back(i);
    s.centre.push_back({v.x[i], v.y[i], v.z[i]});
    s.velocity.push_back({v.vx[i], v.vy[i], v.vz[i]});
    s.spin.push_back({v.wx[i], v.wy[i], v.wz[i]});
    s.radius.push_back(v.radius[i]);
    s.mass.push_back(v.mass[i]);
  }
  return s;
}

namespace {
StateTotals totals_of(const ParticleView& v, double z_level) {
  StateTotals t;
  for (std::size_t i = 0; i < v.count; ++i) {
    const double v2 = v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i];
    const double w2 = v.wx[i] * v.wx[i] + v.wy[i] * v.wy[i] + v.wz[i] * v.wz[i];
    t.kinetic_translational += translational_kinetic_energy(v.mass[i], v2);
    t.kinetic_rotational += rotational_kinetic_energy(v.mass[i], v.radius[i], w2);
    t.contacts += v.contacts[i];
    t.above += v.z[i] > z_level;
  }
  return t;
}
}  // namespace

StateTotals Backend::totals(double z_level) { return totals_of(host_view(), z_level); }

std::vector<StateTotals> Backend::replica_totals(const std::vector<double>& z_level) {
  const int replicas = replica_count();
  if (static_cast<int>(z_level.size()) != replicas)
    throw std::invalid_argument("replica_totals: one level per replica");
  if (replicas == 1) return {totals(z_level[0])};
  const ParticleView all = host_view();
  std::vector<StateTotals> out(replicas);
  for (int r = 0; r < replicas; ++r)
    out[r] = totals_of(slice_of(all, replica_first(r), replica_first(r + 1) - replica_first(r)), z_level[r]);
  return out;
}

TopLayer Backend::top_layer(double level) {
  const ParticleView v = host_view();
  TopLayer t;
  for (std::size_t i = 0; i < v.count; ++i)
    if (v.z[i] + v.radius[i] >= level)
      t.index.push_back(i), t.centre.push_back({v.x[i], v.y[i], v.z[i]}), t.radius.push_back(v.radius[i]);
  return t;
}

bool Backend::sample_fields(const std::vector<FieldGridParams>&, Vec3d, const std::vector<double>&) { return false; }
bool Backend::take_field_sums(std::vector<double>&, double&) { return false; }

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
  return make_backend(kind, std::vector<Scene>{scene}, opt);
}

void check_backend_choice(const std::string& kind, const BackendOptions& opt) {
  if (kind == "cpu" && !opt.precision.empty() && opt.precision != "double")
    throw std::runtime_error("--precision " + opt.precision + ": the CPU backend computes in double only");
  std::string why;
  if (kind == "cuda" && !cuda_available(&why)) throw std::runtime_error("--backend cuda: not available: " + why);
}

std::unique_ptr<Backend> make_backend(const std::string& kind, const std::vector<Scene>& replicas,
                                      const BackendOptions& opt) {
  if (replicas.empty()) throw std::invalid_argument("make_backend: no scene");
  check_backend_choice(kind, opt);
  if (kind == "cpu") return std::make_unique<CpuBackend>(replicas, opt);
  if (kind == "cuda" || kind == "auto") {
    // Every scene the loader accepts runs on either backend: the CUDA kernels have the CPU loops'
    // variants (frictionless, rotation off, 2D). What can still stop CUDA is the machine or the build.
    std::string why;
    if (cuda_available(&why)) {
#ifdef SANDGLASS_WITH_CUDA
      return make_cuda_backend(replicas, opt);
#endif
    }
    BackendOptions cpu = opt;
    cpu.precision.clear();  // auto on a machine without a GPU: the CPU, in double
    return std::make_unique<CpuBackend>(replicas, cpu);
  }
  throw std::runtime_error("unknown backend \"" + kind + "\"; one of cpu, cuda, auto");
}

}  // namespace sg
