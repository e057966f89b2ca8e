// CUDA–OpenGL interop for the grain instance buffer (built when SANDGLASS_RENDER_CUDA_INTEROP is
// defined, i.e. with the CUDA backend): the renderer's GL buffer is registered with CUDA once (again
// only when it grows), mapped for each frame, handed as a device pointer to a fill callback — the app
// passes backend.pack_instances(ptr, MemorySpace::Device, g) — and unmapped before drawing, so the
// grains never pass through host memory.
#pragma once

#include <cstddef>
#include <functional>

#include "core/state/grain_instance.h"
#include "render/gl/gl_renderer.h"

namespace sg::render {

class CudaInstanceBuffer {
 public:
  // The context of `renderer` must be current; the CUDA device must be the one of its EGL device.
  explicit CudaInstanceBuffer(GlRenderer& renderer);
  ~CudaInstanceBuffer();
  CudaInstanceBuffer(const CudaInstanceBuffer&) = delete;
  CudaInstanceBuffer& operator=(const CudaInstanceBuffer&) = delete;

  // Maps a buffer of at least `count` records into CUDA, calls fill(device pointer), unmaps. Then
  // GlRenderer::draw(scene, count) draws them. Throws std::runtime_error with CUDA's message on failure.
  void fill(std::size_t count, const std::function<void(GrainInstance* device)>& fill);

 private:
  GlRenderer& renderer_;
  unsigned registered_buffer_ = 0;  // GL name of the buffer registered in resource_
  void* resource_ = nullptr;        // cudaGraphicsResource_t
};

// Host records copied once to device memory, for the render benchmark's interop path: copy_to() is a
// device-to-device copy into a mapped buffer, standing in for the backend's pack kernel.
class DeviceInstances {
 public:
  DeviceInstances(const GrainInstance* host, std::size_t count);
  ~DeviceInstances();
  DeviceInstances(const DeviceInstances&) = delete;
  DeviceInstances& operator=(const DeviceInstances&) = delete;
  void copy_to(GrainInstance* device_destination) const;
  std::size_t size() const { return count_; }

 private:
  GrainInstance* device_ = nullptr;
  std::size_t count_ = 0;
};

}  // namespace sg::render
