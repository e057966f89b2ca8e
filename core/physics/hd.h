// SG_HD: marks the physics functions that both the CPU loops and the CUDA kernels call.
//
// Every contact law, wall contact and integrator step in core/physics is an inline function template
// over the floating-point type, with this qualifier, so that there is one source of the physics: the
// CPU backend instantiates it in its OpenMP loops, the CUDA backend in its kernels.
#pragma once

#if defined(__CUDACC__)
#define SG_HD __host__ __device__ __forceinline__
#else
#define SG_HD inline
#endif

// SG_HD_LOOP_BODY: the per-grain routines of a step (core/backend/grain_*.h, the neighbour build),
// inlined into the host's OpenMP loops too, as they are into the kernels: a call per grain keeps the
// compiler from scheduling the contact law with the loop (measured: 10 % slower on the CPU).
#if defined(__CUDACC__)
#define SG_HD_LOOP_BODY __host__ __device__ __forceinline__
#elif defined(__GNUC__)
#define SG_HD_LOOP_BODY inline __attribute__((always_inline))
#else
#define SG_HD_LOOP_BODY inline
#endif

// GLM marks its functions __host__ __device__ itself when compiled by nvcc; we use its vectors in the
// physics so that no second vector library exists in the project.
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace sg {

template <class Real>
using Vec3 = glm::vec<3, Real, glm::defaultp>;

}  // namespace sg
