// Compiled only with SANDGLASS_HAVE_CUDA (render/CMakeLists.txt). cuda_gl_interop.h needs the GL types,
// which gl_api.h's <GL/glcorearb.h> provides, so it comes after the renderer's headers.
#include "render/gl/cuda_instance_buffer.h"

#include <cuda_gl_interop.h>
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace sg::render {

namespace {
void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA–OpenGL interop: ") + what + ": " + cudaGetErrorString(e));
}
}  // namespace

CudaInstanceBuffer::CudaInstanceBuffer(GlRenderer& renderer) : renderer_(renderer) {}

CudaInstanceBuffer::~CudaInstanceBuffer() {
  if (resource_) cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource_t>(resource_));
}

void CudaInstanceBuffer::fill(std::size_t count, const std::function<void(GrainInstance*)>& fill) {
  const unsigned buffer = renderer_.instance_buffer(count);
  if (buffer != registered_buffer_) {  // first use, or the buffer grew into a new GL object
    if (resource_) check(cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource_t>(resource_)), "unregister");
    resource_ = nullptr;
    cudaGraphicsResource_t r = nullptr;
    check(cudaGraphicsGLRegisterBuffer(&r, buffer, cudaGraphicsRegisterFlagsWriteDiscard), "cudaGraphicsGLRegisterBuffer");
    resource_ = r;
    registered_buffer_ = buffer;
  }
  auto r = static_cast<cudaGraphicsResource_t>(resource_);
  check(cudaGraphicsMapResources(1, &r, nullptr), "cudaGraphicsMapResources");
  void* ptr = nullptr;
  std::size_t bytes = 0;
  check(cudaGraphicsResourceGetMappedPointer(&ptr, &bytes, r), "cudaGraphicsResourceGetMappedPointer");
  if (bytes < count * sizeof(GrainInstance)) {
    cudaGraphicsUnmapResources(1, &r, nullptr);
    throw std::runtime_error("CUDA–OpenGL interop: the mapped instance buffer is smaller than the grains");
  }
  try {
    fill(static_cast<GrainInstance*>(ptr));
  } catch (...) {
    cudaGraphicsUnmapResources(1, &r, nullptr);
    throw;
  }
  // Unmapping orders the fill before any GL use of the buffer.
  check(cudaGraphicsUnmapResources(1, &r, nullptr), "cudaGraphicsUnmapResources");
}

DeviceInstances::DeviceInstances(const GrainInstance* host, std::size_t count) : count_(count) {
  check(cudaMalloc(reinterpret_cast<void**>(&device_), count * sizeof(GrainInstance) + 1), "cudaMalloc");
  check(cudaMemcpy(device_, host, count * sizeof(GrainInstance), cudaMemcpyHostToDevice), "cudaMemcpy to device");
}

DeviceInstances::~DeviceInstances() { cudaFree(device_); }

void DeviceInstances::copy_to(GrainInstance* dst) const {
  check(cudaMemcpy(dst, device_, count_ * sizeof(GrainInstance), cudaMemcpyDeviceToDevice), "cudaMemcpy on the device");
}

}  // namespace sg::render
