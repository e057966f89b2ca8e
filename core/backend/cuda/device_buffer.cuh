// An owning, typed device allocation (cudaMalloc / cudaFree), resizable, never copied implicitly.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/backend/cuda/cuda_check.cuh"

namespace sg::cuda {

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(std::size_t n) { resize(n); }
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept : ptr_(o.ptr_), size_(o.size_) { o.ptr_ = nullptr, o.size_ = 0; }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
    return *this;
  }

  // Contents are not preserved.
  void resize(std::size_t n) {
    if (n == size_) return;
    release();
    if (n) SG_CUDA(cudaMalloc(reinterpret_cast<void**>(&ptr_), n * sizeof(T)));
    size_ = n;
  }
  void upload(const std::vector<T>& host) {
    resize(host.size());
    if (size_) SG_CUDA(cudaMemcpy(ptr_, host.data(), size_ * sizeof(T), cudaMemcpyHostToDevice));
  }
  // The same, queued on stream s (the host vector may go once this returns: pageable memory is staged).
  void upload(const std::vector<T>& host, cudaStream_t s) {
    resize(host.size());
    if (size_) SG_CUDA(cudaMemcpyAsync(ptr_, host.data(), size_ * sizeof(T), cudaMemcpyHostToDevice, s));
  }
  void download(std::vector<T>& host) const {
    host.resize(size_);
    if (size_) SG_CUDA(cudaMemcpy(host.data(), ptr_, size_ * sizeof(T), cudaMemcpyDeviceToHost));
  }
  void zero(cudaStream_t s = nullptr) {
    if (size_) SG_CUDA(cudaMemsetAsync(ptr_, 0, size_ * sizeof(T), s));
  }

  T* data() { return ptr_; }
  const T* data() const { return ptr_; }
  std::size_t size() const { return size_; }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
  }

 private:
  void release() {
    if (ptr_) cudaFree(ptr_);
    ptr_ = nullptr;
    size_ = 0;
  }
  T* ptr_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace sg::cuda
