// Particle state: structure of arrays, owned by a backend. Everyone else reads it through ParticleView.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sg {

// Where a view's arrays live. Host arrays can be read directly; device arrays (CUDA backend) are
// read by kernels or mapped into OpenGL, never dereferenced on the host.
enum class MemorySpace { Host, Device };

// Grain state, one entry per grain in the simulation, in the backend's current order (which may
// change: use `id` to follow a grain). SI units.
struct ParticleState {
  std::vector<double> x, y, z;     // position of the centre, m                    (n each)
  std::vector<double> vx, vy, vz;  // velocity, m/s                                (n each)
  std::vector<double> wx, wy, wz;  // angular velocity, rad/s                      (n each)
  std::vector<double> fx, fy, fz;  // total force at the last evaluation incl. gravity, N  (n each)
  std::vector<double> tx, ty, tz;  // total contact torque at the last evaluation, N m      (n each)
  std::vector<double> radius;      // m                                            (n)
  std::vector<double> mass;        // kg                                           (n)
  std::vector<std::int32_t> material;  // index into the scene's materials          (n)
  std::vector<std::int32_t> id;        // stable grain id, 0 … N−1 at creation      (n)
  std::vector<std::int32_t> contacts;  // contacts at the last force evaluation (grains + walls)  (n)

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Keep only the grains whose `keep` flag is set, preserving their order.
  void compact(const std::vector<char>& keep);
};

// Read-only view of the particle state. Pointers are valid until the backend next steps or changes
// the number of grains.
struct ParticleView {
  MemorySpace space = MemorySpace::Host;
  std::size_t count = 0;
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;
  const double *wx = nullptr, *wy = nullptr, *wz = nullptr;
  const double *fx = nullptr, *fy = nullptr, *fz = nullptr;
  const double *radius = nullptr, *mass = nullptr;
  const std::int32_t *material = nullptr, *id = nullptr, *contacts = nullptr;
};

// View of a host-side state.
ParticleView make_host_view(const ParticleState& s);

// A copy of host view `v` (torques, which a view does not carry, are zero).
ParticleState copy_of(const ParticleView& v);

}  // namespace sg
