// The pair-property tables every backend precomputes on the host from the scene, in its precision.
#pragma once

#include <vector>

#include "core/physics/material.h"
#include "core/scene/scene.h"

namespace sg {

// Grain–grain pairs, indexed [material_i * n_materials + material_j].
template <class Real>
std::vector<PairMaterial<Real>> grain_pair_table(const Scene& s) {
  const int n = static_cast<int>(s.materials.size());
  std::vector<PairMaterial<Real>> t(static_cast<std::size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      t[a * n + b] = make_pair_material<Real>(s.materials[a], s.materials[b], s.pair_e(a, b), s.pair_mu(a, b),
                                              s.normal_model);
  return t;
}

// Grain–wall pairs for the scene's walls, indexed [grain material * n_walls + wall].
template <class Real>
std::vector<PairMaterial<Real>> wall_pair_table(const Scene& s) {
  const int n = static_cast<int>(s.materials.size());
  const std::size_t nw = s.walls.size();
  std::vector<PairMaterial<Real>> t(static_cast<std::size_t>(n) * nw);
  for (int a = 0; a < n; ++a)
    for (std::size_t w = 0; w < nw; ++w) {
      const int b = s.walls[w].material;
      t[a * nw + w] = make_pair_material<Real>(s.materials[a], s.materials[b], s.pair_e(a, b), s.pair_mu(a, b),
                                               s.normal_model);
    }
  return t;
}

}  // namespace sg
