// An owning, typed device allocation (cudaMalloc / cudaFree), resizable, never copied implicitly.
#pragma once

#include <algorithm>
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
  DeviceBuffer(DeviceBuffer&& o) noexcept : ptr_(o.ptr_), size_(o.size_), capacity_(o.capacity_) {
    o.ptr_ = nullptr, o.size_ = 0, o.capacity_ = 0;
  }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    swap(o);
    return *this;
  }

  // Contents are not preserved.
  void resize(std::size_t n) {
    if (n == size_) return;
    release();
    if (n) SG_CUDA(cudaMalloc(reinterpret_cast<void**>(&ptr_), n * sizeof(T)));
    size_ = capacity_ = n;
  }
  // n elements, reallocating only to grow (by at least half again): for scratch whose size changes at
  // every use, since a cudaFree waits for the whole device. Contents are not preserved.
  void fit(std::size_t n) {
    if (n <= capacity_) {
      size_ = n;
      return;
    }
    const std::size_t capacity = std::max(n, capacity_ + capacity_ / 2);
    release();
    SG_CUDA(cudaMalloc(reinterpret_cast<void**>(&ptr_), capacity * sizeof(T)));
    size_ = n, capacity_ = capacity;
  }
  // upload(host, s) into a buffer that fit()s the host's size.
  void upload_fit(const std::vector<T>& host, cudaStream_t s) {
    fit(host.size());
    if (size_) SG_CUDA(cudaMemcpyAsync(ptr_, host.data(), size_ * sizeof(T), cudaMemcpyHostToDevice, s));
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
    std::swap(capacity_, o.capacity_);
  }

 private:
  void release() {
    if (ptr_) cudaFree(ptr_);
    ptr_ = nullptr;
    size_ = capacity_ = 0;
  }
  T* ptr_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;  // elements in use, elements allocated
};

}  // namespace sg::cuda
