// The CUDA backend: same physics as the CPU backend (core/physics), particle state in device arrays.
// This header has no CUDA types, so the rest of core can include it in any build.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/backend/backend.h"

namespace sg {

// Make a CUDA backend holding one replica per scene, in the precision of opt.precision ("float" or
// "double"). Throws with the reason when no GPU can be used.
std::unique_ptr<Backend> make_cuda_backend(const std::vector<Scene>& replicas, const BackendOptions& opt);

// Whether a CUDA device can be used (with the reason when not).
bool cuda_device_usable(std::string* reason);

// Name, memory and compute capability of the current CUDA device ("" when none).
std::string cuda_device_name();

}  // namespace sg
