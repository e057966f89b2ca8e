// CudaBackend<Real>'s step graph: a run of steps as one CUDA graph launch, with no host round trip
// inside it. The graph is
//
//   WHILE (steps left > 0) {                 condition set by step_end_kernel
//     kick_drift_kernel                       closing half kick + opening half kick + drift
//     decide_rebuild_kernel                   IF condition := a grain moved more than half the skin
//     IF { rebuild_device() }                 bounds, grid, cell sort, reorder, list build, finish
//     forces_kernel; step_end_kernel          steps left −= 1, or stop if the list build overflowed
//   }
//
// The kernels and their order are exactly those of the stepwise path (host_step), so the two give
// bit-identical results. A list that overflows its capacity inside the graph "poisons" the step: the
// rest of the step does nothing, the loop stops, and the host grows the list, finishes the step and
// goes on. The graph bakes in buffer addresses and sizes; it is captured again when layout_ changes.
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

template <class Real>
void CudaBackend<Real>::release_graph() {
  if (graph_exec_) cudaGraphExecDestroy(graph_exec_);
  graph_exec_ = nullptr;
  graph_layout_ = ~0ULL;
}

template <class Real>
void CudaBackend<Real>::capture_graph() {
  release_graph();
  cudaStream_t s = stream_;
  cudaGraph_t top = nullptr;
  SG_CUDA(cudaGraphCreate(&top, 0));
  cudaGraphConditionalHandle loop, rebuild_if;
  SG_CUDA(cudaGraphConditionalHandleCreate(&loop, top, 1, cudaGraphCondAssignDefault));
  SG_CUDA(cudaGraphConditionalHandleCreate(&rebuild_if, top, 0, 0));

  cudaGraphNodeParams wp{};
  wp.type = cudaGraphNodeTypeConditional;
  wp.conditional.handle = loop, wp.conditional.type = cudaGraphCondTypeWhile, wp.conditional.size = 1;
  cudaGraphNode_t while_node;
  SG_CUDA(cudaGraphAddNode(&while_node, top, nullptr, nullptr, 0, &wp));
  cudaGraph_t body = wp.conditional.phGraph_out[0];

  // Captures the launches that `work` makes into a new graph.
  auto capture = [&](auto&& work) {
    cudaGraph_t g = nullptr;
    SG_CUDA(cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal));
    work();
    SG_CUDA(cudaStreamEndCapture(s, &g));
    return g;
  };
  cudaGraph_t pre = capture([&] {
    kick_drift(2, dt_);
    cuda::launch_decide_rebuild(need_rebuild(), rebuild_if, s);
  });
  cudaGraphNode_t pre_node, if_node, post_node;
  SG_CUDA(cudaGraphAddChildGraphNode(&pre_node, body, nullptr, 0, pre));

  cudaGraphNodeParams ip{};
  ip.type = cudaGraphNodeTypeConditional;
  ip.conditional.handle = rebuild_if, ip.conditional.type = cudaGraphCondTypeIf, ip.conditional.size = 1;
  SG_CUDA(cudaGraphAddNode(&if_node, body, &pre_node, nullptr, 1, &ip));
  SG_CUDA(cudaStreamBeginCaptureToGraph(s, ip.conditional.phGraph_out[0], nullptr, nullptr, 0,
                                        cudaStreamCaptureModeThreadLocal));
  rebuild_device(nullptr, n_, cuda::kCopyList);
  cudaGraph_t if_body = nullptr;
  SG_CUDA(cudaStreamEndCapture(s, &if_body));

  cudaGraph_t post = capture([&] {
    compute_forces(poisoned());
    cuda::launch_step_end(steps_left(), poisoned(), loop, s);
  });
  SG_CUDA(cudaGraphAddChildGraphNode(&post_node, body, &if_node, 1, post));

  SG_CUDA(cudaGraphInstantiate(&graph_exec_, top, 0));
  cudaGraphDestroy(pre);
  cudaGraphDestroy(post);
  cudaGraphDestroy(top);
  graph_layout_ = layout_;
  ++counters_.graph_captures;
}

template <class Real>
std::uint64_t CudaBackend<Real>::graph_steps(std::uint64_t steps) {
  if (graph_layout_ != layout_) capture_graph();
  // Steps to run, through pinned memory, then the graph.
  *staged_steps_ = steps;
  SG_CUDA(cudaMemcpyAsync(steps_left(), staged_steps_, sizeof *staged_steps_, cudaMemcpyHostToDevice, stream_));
  SG_CUDA(cudaGraphLaunch(graph_exec_, stream_));
  read_flags();
  std::uint64_t left = host_control_->steps_left;
  const std::uint64_t done = steps - left;
  counters_.steps += done;
  time_ += static_cast<double>(done) * dt_seconds_;
  if (host_control_->poisoned) {  // the list overflowed in the next step: grow it and finish that step here
    finish_overflowed_rebuild(order_sorted_.data(), n_);
    compute_forces();
    counters_.steps += 1;
    time_ += dt_seconds_;
    --left;
  }
  return left;
}

#define SG_GRAPH_MEMBERS(R)                      \
  template void CudaBackend<R>::release_graph(); \
  template void CudaBackend<R>::capture_graph(); \
  template std::uint64_t CudaBackend<R>::graph_steps(std::uint64_t);
SG_GRAPH_MEMBERS(float)
SG_GRAPH_MEMBERS(double)
#undef SG_GRAPH_MEMBERS

}  // namespace sg::cuda_detail
