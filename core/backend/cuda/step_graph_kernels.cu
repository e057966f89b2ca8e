// The two one-thread kernels that steer the step loop inside a CUDA graph (cuda_step_graph.cu): they
// set the conditions of the rebuild IF node and of the step WHILE node on the device, so that a run
// of steps needs no host round trip.
#include "core/backend/cuda/kernels.cuh"

namespace sg::cuda {

namespace {
__global__ void decide_rebuild_kernel(const int* need_rebuild, cudaGraphConditionalHandle rebuild_if) {
  cudaGraphSetConditional(rebuild_if, *need_rebuild ? 1u : 0u);
}

__global__ void step_end_kernel(unsigned long long* steps_left, const int* poisoned, cudaGraphConditionalHandle loop) {
  if (*poisoned) {  // the list overflowed in this step: stop; the host finishes the step
    cudaGraphSetConditional(loop, 0u);
    return;
  }
  const unsigned long long left = --*steps_left;
  cudaGraphSetConditional(loop, left > 0 ? 1u : 0u);
}
}  // namespace

void launch_decide_rebuild(const int* need_rebuild, cudaGraphConditionalHandle rebuild_if, cudaStream_t s) {
  decide_rebuild_kernel<<<1, 1, 0, s>>>(need_rebuild, rebuild_if);
  SG_CUDA_LAUNCHED("decide_rebuild_kernel");
}

void launch_step_end(unsigned long long* steps_left, const int* poisoned, cudaGraphConditionalHandle loop,
                     cudaStream_t s) {
  step_end_kernel<<<1, 1, 0, s>>>(steps_left, poisoned, loop);
  SG_CUDA_LAUNCHED("step_end_kernel");
}

}  // namespace sg::cuda
