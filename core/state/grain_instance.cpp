#include "core/state/grain_instance.h"

#include "core/state/drawn_free_fall.h"

#include <limits>
#include <stdexcept>

namespace sg {

namespace {
// drawn_free_fall_deviation of grain i of a host view (+∞ where its mass is unknown).
double drawn_deviation(const ParticleView& v, std::size_t i, const glm::dvec3& gravity, double g) {
  const double m = v.mass ? v.mass[i] : 0.0;
  if (!(m > 0)) return std::numeric_limits<double>::infinity();
  if (!(g > 0)) return 0.0;  // no gravity: every grain is in "free fall", as the statistics' test says
  const glm::dvec3 a(v.fx[i] / m - gravity.x, v.fy[i] / m - gravity.y, v.fz[i] / m - gravity.z);
  const double speed2 = v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i];
  return drawn_free_fall_deviation(glm::length(a) / g, speed2, v.radius[i], g);
}
}  // namespace

void pack_grain_instances(const ParticleView& v, const glm::dvec3& gravity, GrainInstance* dst) {
  if (v.space != MemorySpace::Host) throw std::runtime_error("pack_grain_instances: the view is not in host memory");
  const double g = glm::length(gravity);
  for (std::size_t i = 0; i < v.count; ++i)
    dst[i] = GrainInstance{float(v.x[i]),  float(v.y[i]),  float(v.z[i]),  float(v.radius[i]),
                           float(v.vx[i]), float(v.vy[i]), float(v.vz[i]), float(drawn_deviation(v, i, gravity, g))};
}

std::vector<std::uint8_t> drawn_free_fall_flags(const ParticleView& v, const glm::dvec3& gravity, double epsilon) {
  if (v.space != MemorySpace::Host) throw std::runtime_error("drawn_free_fall_flags: the view is not in host memory");
  const double g = glm::length(gravity);
  std::vector<std::uint8_t> flags(v.count);
  for (std::size_t i = 0; i < v.count; ++i) flags[i] = drawn_deviation(v, i, gravity, g) < epsilon ? 1 : 0;
  return flags;
}

}  // namespace sg
