// Backend::resident_view(): the state where the backend keeps it, with no copy. On the CPU it is the
// host view's own arrays; on the GPU the device arrays in the backend's precision, which another
// module's kernel (here: cudaMemcpy, as a kernel would read them) reads without a host round trip.
#include <gtest/gtest.h>

#ifdef SANDGLASS_WITH_CUDA
#include <cuda_runtime.h>
#endif

#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "support/gpu_skip.h"
#include "support/paths.h"

namespace sg {
namespace {

Scene settling_hopper() {
  return load_scene_file(test::source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
}

TEST(ResidentView, OnTheCpuIsTheHostViewItself) {
  BackendOptions opt;
  opt.threads = 1;
  auto cpu = make_backend("cpu", settling_hopper(), opt);
  cpu->advance(20);
  const ParticleView h = cpu->host_view();
  const ResidentView r = cpu->resident_view();
  EXPECT_EQ(r.space, MemorySpace::Host);
  EXPECT_EQ(r.scalar, ScalarType::Float64);
  EXPECT_EQ(r.count, h.count);
  EXPECT_EQ(r.as<double>(r.x), h.x);
  EXPECT_EQ(r.as<double>(r.vz), h.vz);
  EXPECT_EQ(r.as<double>(r.radius), h.radius);
  EXPECT_EQ(r.id, h.id);
  EXPECT_THROW(r.as<float>(r.x), std::logic_error);
}

#ifdef SANDGLASS_WITH_CUDA
// Download one real array of a device view as doubles.
template <class Real>
std::vector<double> download(const ResidentView& v, const void* field) {
  std::vector<Real> raw(v.count);
  EXPECT_EQ(cudaMemcpy(raw.data(), v.as<Real>(field), v.count * sizeof(Real), cudaMemcpyDeviceToHost), cudaSuccess);
  return {raw.begin(), raw.end()};
}

template <class Real>
void expect_device_view_holds_the_state(const char* precision) {
  BackendOptions opt;
  opt.precision = precision;
  auto gpu = make_backend("cuda", settling_hopper(), opt);
  gpu->advance(300);  // past a rebuild: the arrays are in cell order, not the scene's
  const std::uint64_t copies = gpu->counters().host_copies;
  const ResidentView r = gpu->resident_view();
  EXPECT_EQ(gpu->counters().host_copies, copies) << "resident_view() copied the state to the host";
  ASSERT_EQ(r.space, MemorySpace::Device);
  EXPECT_EQ(r.scalar, sizeof(Real) == 4 ? ScalarType::Float32 : ScalarType::Float64);
  using Other = std::conditional_t<sizeof(Real) == 4, double, float>;
  EXPECT_THROW(r.as<Other>(r.x), std::logic_error);
  cudaPointerAttributes at{};
  ASSERT_EQ(cudaPointerGetAttributes(&at, r.x), cudaSuccess);
  EXPECT_EQ(at.type, cudaMemoryTypeDevice);

  const std::vector<double> x = download<Real>(r, r.x), vz = download<Real>(r, r.vz), rad = download<Real>(r, r.radius);
  std::vector<std::int32_t> id(r.count);
  ASSERT_EQ(cudaMemcpy(id.data(), r.id, r.count * sizeof(std::int32_t), cudaMemcpyDeviceToHost), cudaSuccess);
  const ParticleView h = gpu->host_view();  // the host copy of the same state, for comparison
  EXPECT_EQ(gpu->counters().host_copies, copies + 1);
  ASSERT_EQ(h.count, r.count);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < r.count; ++i)
    differ += id[i] != h.id[i] || x[i] != h.x[i] || vz[i] != h.vz[i] || rad[i] != h.radius[i];
  EXPECT_EQ(differ, 0u) << precision << ": grains whose device array entries differ from the host view";
}

TEST(CudaResidentView, DeviceArraysHoldTheStateInEachPrecision) {
  SKIP_WITHOUT_GPU();
  expect_device_view_holds_the_state<float>("float");
  expect_device_view_holds_the_state<double>("double");
}
#endif  // SANDGLASS_WITH_CUDA

}  // namespace
}  // namespace sg
