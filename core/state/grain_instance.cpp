#include "core/state/grain_instance.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sg {

void pack_grain_instances(const ParticleView& v, const glm::dvec3& gravity, GrainInstance* dst) {
  if (v.space != MemorySpace::Host) throw std::runtime_error("pack_grain_instances: the view is not in host memory");
  const double g = glm::length(gravity);
  for (std::size_t i = 0; i < v.count; ++i) {
    const double m = v.mass ? v.mass[i] : 0.0;
    double dev = std::numeric_limits<double>::infinity();
    if (m > 0) {
      const glm::dvec3 a(v.fx[i] / m - gravity.x, v.fy[i] / m - gravity.y, v.fz[i] / m - gravity.z);
      dev = g > 0 ? glm::length(a) / g : 0.0;
    }
    dst[i] = GrainInstance{float(v.x[i]), float(v.y[i]), float(v.z[i]), float(v.radius[i]),
                           float(v.vx[i]), float(v.vy[i]), float(v.vz[i]), float(dev)};
  }
}

}  // namespace sg
