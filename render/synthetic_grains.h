// Made-up but plausible grains for the render benchmark and the image tests: a jittered packing in
// the lower part of a hopper's or silo's bounds, flowing towards the outlet, plus a free-falling jet
// below it. Deterministic for a seed (its own uniform mapping, not std::uniform_real_distribution).
#pragma once

#include <cstdint>
#include <vector>

#include "core/state/grain_instance.h"
#include "render/camera.h"

namespace sg::render {

struct SyntheticGrainOptions {
  std::size_t count = 1000;
  double radius = 0;             // m; 0: chosen so that the packing fills about 60 % of the bounds
  double outlet_half_width = 0;  // m; the jet's half width (0: 10 % of the bounds' width)
  double jet_fraction = 0.03;    // share of the grains in the free-falling jet below z = 0
  bool cylinder = false;         // a silo: keep grains inside the inscribed cylinder
  std::uint64_t seed = 1;
};

std::vector<GrainInstance> synthetic_grains(const Bounds3& bounds, const SyntheticGrainOptions& options);

}  // namespace sg::render
