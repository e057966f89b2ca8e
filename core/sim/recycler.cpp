#include "core/sim/recycler.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace sg {

std::vector<Vec3d> place_at_top(const TopLayer& top, const std::vector<std::size_t>& movers,
                                const std::vector<double>& mover_radius, const HopperSpec& h, std::mt19937_64& rng) {
  const double dmax = h.sizes.largest();
  const std::unordered_set<std::size_t> moving(movers.begin(), movers.end());
  // The band is fixed just below the top of the walls, not above the highest grain that stays: that
  // would count the grains re-inserted earlier and still falling, so every batch would go in above the
  // last one and the band would climb without bound. Grains that are there already, falling or
  // resting, are obstacles; a pile that fills the band pushes new grains up (see the attempt loop).
  const double band_lo = h.height - 3.0 * dmax;
  // Obstacles: grains that stay and reach into the band (+ the ones placed so far).
  struct Ball { Vec3d c; double r; };
  std::vector<Ball> obstacles;
  for (std::size_t k = 0; k < top.index.size(); ++k)
    if (!moving.count(top.index[k]) && top.centre[k].z + top.radius[k] > band_lo - dmax)
      obstacles.push_back({top.centre[k], top.radius[k]});

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3d> out;
  out.reserve(movers.size());
  for (std::size_t m = 0; m < movers.size(); ++m) {
    const double r = mover_radius[m];
    Vec3d p{0, 0, 0};
    for (int attempt = 0;; ++attempt) {
      // Every 32 failed tries the band moves up by a diameter, so a place is always found.
      const double lo = band_lo + (attempt / 32) * dmax;
      if (h.shape == HopperSpec::Shape::Cylinder) {
        // Uniform in the disc of radius R − r (rejection from its square).
        const double reach = 0.5 * h.width - r;
        do {
          p.x = reach * (2 * unit(rng) - 1);
          p.y = reach * (2 * unit(rng) - 1);
        } while (p.x * p.x + p.y * p.y > reach * reach);
      } else {
        p.x = -0.5 * h.width + r + unit(rng) * (h.width - 2 * r);
        p.y = r + unit(rng) * std::max(0.0, h.thickness - 2 * r);
        if (h.planar) p.y = 0.5 * h.thickness;  // the plane of a 2D hopper (as the fill)
      }
      p.z = lo + r + unit(rng) * 2.0 * dmax;
      bool free = true;
      for (const Ball& b : obstacles) {
        const Vec3d d = p - b.c;
        if (glm::dot(d, d) < (r + b.r) * (r + b.r)) { free = false; break; }
      }
      if (free) break;
    }
    obstacles.push_back({p, r});
    out.push_back(p);
  }
  return out;
}

}  // namespace sg
