// CUDA–OpenGL interop on a GPU: the grains packed by the CUDA backend straight into the mapped GL
// buffer render the same image as the same state packed on the host and uploaded. Skips, with the
// reason, without a GPU or without an OpenGL platform.
#include <gtest/gtest.h>

#ifdef SANDGLASS_RENDER_CUDA_INTEROP
#include <cstdlib>

#include "core/scene/scene_loader.h"
#include "render/gl/cuda_instance_buffer.h"
#include "render/gl/gl_test_scenes.h"
#include "support/gpu_skip.h"
#include "support/paths.h"

namespace sg::test {
namespace {

TEST(GlInterop, DevicePackedGrainsRenderTheHostUploadImage) {
  SKIP_WITHOUT_GPU();
  SG_REQUIRE_RENDERER(renderer);
  const Scene s = load_scene_file(source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
  auto gpu = make_backend("cuda", s, BackendOptions{});
  gpu->advance(300);
  const std::size_t n = gpu->grain_count();
  render::ViewOptions options;
  options.width = 480, options.height = 320;
  options.speed_range = render::ColourRange{0.0, 1.0};  // fixed: the interop path does not see the speeds
  const render::SceneGeometry geometry = render::scene_geometry(s);
  const render::RenderScene scene = render::build_render_scene(geometry, options, render::FrameInfo{}, 1.0);

  std::vector<GrainInstance> host(n);
  gpu->pack_instances(host.data(), MemorySpace::Host, s.gravity);
  renderer->upload_instances(host.data(), n);
  renderer->draw(scene, n);
  const render::RgbaImage uploaded = renderer->read_pixels();

  render::CudaInstanceBuffer interop(*renderer);
  interop.fill(n, [&](GrainInstance* d) { gpu->pack_instances(d, MemorySpace::Device, s.gravity); });
  renderer->draw(scene, n);
  const render::RgbaImage mapped = renderer->read_pixels();

  ASSERT_EQ(uploaded.pixels.size(), mapped.pixels.size());
  std::size_t differ = 0, grain_pixels = 0;
  const render::Rgba8 bg = render::to_rgba8(render::RenderScene{}.background);
  for (std::size_t p = 0; p < uploaded.pixels.size(); p += 4) {
    differ += std::abs(uploaded.pixels[p] - mapped.pixels[p]) + std::abs(uploaded.pixels[p + 1] - mapped.pixels[p + 1]) +
                  std::abs(uploaded.pixels[p + 2] - mapped.pixels[p + 2]) > 3;
    grain_pixels += uploaded.pixels[p] != bg.r || uploaded.pixels[p + 1] != bg.g || uploaded.pixels[p + 2] != bg.b;
  }
  std::printf("interop vs host upload: %zu of %zu pixels differ; %zu pixels not background\n", differ,
              uploaded.pixels.size() / 4, grain_pixels);
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(grain_pixels, 1000u) << "nothing was drawn";
}

}  // namespace
}  // namespace sg::test
#endif
