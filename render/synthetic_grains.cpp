#include "render/synthetic_grains.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace sg::render {

std::vector<GrainInstance> synthetic_grains(const Bounds3& b, const SyntheticGrainOptions& o) {
  std::mt19937_64 rng(o.seed);
  const auto uniform = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
  const glm::dvec3 size = b.size();
  const double top = std::max(b.hi.z, 1e-6);  // the packing sits on z = 0
  const double volume = size.x * size.y * top * (o.cylinder ? 0.785 : 1.0);
  const double r = o.radius > 0 ? o.radius : 0.5 * std::cbrt(0.6 * volume / std::max<double>(o.count, 1)) / 1.1;
  const double spacing = 2.2 * r;
  const double half_jet = o.outlet_half_width > 0 ? o.outlet_half_width : 0.1 * size.x;
  const double width_scale = 0.2 * size.x;  // m: how far from the outlet the flow slows

  const std::size_t jet = std::size_t(o.jet_fraction * double(o.count));
  std::vector<GrainInstance> out;
  out.reserve(o.count);
  // Packing on a lattice from the bottom up, skipping sites outside a silo's cylinder.
  const int nx = std::max(1, int(size.x / spacing)), ny = std::max(1, int(size.y / spacing));
  for (int k = 0; out.size() + jet < o.count; ++k) {
    for (int j = 0; j < ny && out.size() + jet < o.count; ++j)
      for (int i = 0; i < nx && out.size() + jet < o.count; ++i) {
        const double x = b.lo.x + (i + 0.5) * spacing + 0.1 * r * (uniform() - 0.5);
        const double y = b.lo.y + (j + 0.5) * spacing + 0.1 * r * (uniform() - 0.5);
        const double z = r + k * spacing;
        if (o.cylinder && std::hypot(x - b.centre().x, y - b.centre().y) > 0.5 * size.x - r) continue;
        const double d = std::hypot(x - b.centre().x, z);
        const float v = float(1.2 * std::exp(-d / width_scale));
        out.push_back({float(x), float(y), float(z), float(r), float(-0.3 * v * (x - b.centre().x) / (d + r)), 0.0f, -v,
                       float(0.3 + uniform())});
      }
  }
  // The jet: falling with g for up to the bounds' depth below the outlet, in free fall.
  const double depth = std::max(-b.lo.z, 4 * r);
  for (std::size_t n = 0; n < jet; ++n) {
    const double x = b.centre().x + (2 * uniform() - 1) * (half_jet - r);
    const double y = o.cylinder ? b.centre().y + (2 * uniform() - 1) * (half_jet - r) : b.centre().y + (uniform() - 0.5) * (size.y - 2 * r);
    const double z = -uniform() * depth;
    const float v = float(std::sqrt(0.8 + 2 * 9.81 * -z));
    out.push_back({float(x), float(y), float(z), float(r), 0.0f, 0.0f, -v, 0.0f});
  }
  return out;
}

}  // namespace sg::render
