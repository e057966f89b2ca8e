// Error checking for every CUDA call, and a debug mode that synchronises after each launch.
#pragma once

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace sg::cuda {

// Throws std::runtime_error naming the call, file and line.
inline void check(cudaError_t e, const char* what, const char* file, int line) {
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("CUDA error in ") + what + " at " + file + ":" + std::to_string(line) +
                             ": " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}

// SANDGLASS_CUDA_DEBUG=1 in the environment: synchronise and check after every kernel launch.
bool debug_sync_enabled();

}  // namespace sg::cuda

#define SG_CUDA(call) ::sg::cuda::check((call), #call, __FILE__, __LINE__)
#define SG_CUDA_LAUNCHED(name)                                                        \
  do {                                                                                \
    ::sg::cuda::check(cudaGetLastError(), name, __FILE__, __LINE__);                  \
    if (::sg::cuda::debug_sync_enabled())                                             \
      ::sg::cuda::check(cudaDeviceSynchronize(), name " (debug sync)", __FILE__, __LINE__); \
  } while (0)
