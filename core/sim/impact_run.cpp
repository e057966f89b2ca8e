#include "core/sim/impact_run.h"

#include <algorithm>
#include <cmath>

#include "core/physics/wall.h"

namespace sg {

namespace {

// Deepest overlap of the scene's contact: grain–grain for two grains, else grain 0 with the walls.
// Negative while apart (the gap), so that the zero crossings can be interpolated.
double overlap(const Scene& scene, const ParticleView& v) {
  const Vec3d x0{v.x[0], v.y[0], v.z[0]};
  if (v.count >= 2) {
    const Vec3d d = x0 - Vec3d{v.x[1], v.y[1], v.z[1]};
    return v.radius[0] + v.radius[1] - std::sqrt(glm::dot(d, d));
  }
  double deepest = -1e300;
  for (const auto& w : scene.walls) {
    ContactPoint<double> c;
    if (grain_wall_contact(w, x0, Vec3d{0, 0, 0}, Vec3d{0, 0, 0}, v.radius[0], 1.0, c))
      deepest = std::max(deepest, c.overlap);
    else if (w.kind == WallKind::Plane)
      deepest = std::max(deepest, v.radius[0] - glm::dot(x0 - w.origin, w.normal));
  }
  return deepest;
}


}  // namespace

ImpactRecord run_impact(const Scene& scene, const std::string& backend_kind, const BackendOptions& options) {
  auto backend = make_backend(backend_kind, scene, options);
  ImpactRecord rec;
  rec.grains = backend->grain_count();
  const double dt = scene.dt;
  const auto steps = static_cast<long long>(scene.end_time / dt);
  double prev = overlap(scene, backend->host_view());
  double t_start = -1;
  bool in_contact = prev > 0;
  if (in_contact) t_start = 0;
  for (long long k = 1; k <= steps; ++k) {
    backend->advance(1);
    const ParticleView v = backend->host_view();
    const double d = overlap(scene, v);
    if (!in_contact && d > 0) {
      in_contact = true;
      t_start = (k - 1) * dt + dt * (-prev) / (d - prev);  // linear zero crossing
    }
    if (in_contact) {
      rec.max_overlap = std::max(rec.max_overlap, d);
      rec.max_force = std::max(rec.max_force, std::sqrt(v.fx[0] * v.fx[0] + v.fy[0] * v.fy[0] + v.fz[0] * v.fz[0]));
      if (d <= 0) {
        rec.contact_time = (k - 1) * dt + dt * prev / (prev - d) - t_start;
        rec.separated = true;
        backend->advance(3);  // no force acts any more: these steps only carry the grains apart
        rec.after = copy_of(backend->host_view());
        rec.steps = backend->counters().steps;
        return rec;
      }
    }
    prev = d;
  }
  rec.steps = backend->counters().steps;
  return rec;
}

ImpactRecord run_impact(const Scene& scene, const std::string& backend) {
  BackendOptions options;
  options.threads = 1;
  return run_impact(scene, backend, options);
}

}  // namespace sg
