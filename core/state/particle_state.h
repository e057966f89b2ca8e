// Particle state: structure of arrays, owned by a backend. Everyone else reads it through ParticleView.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/state/grain_arrays.h"

namespace sg {

class ByteWriter;
class ByteReader;

// Where a view's arrays live. Host arrays can be read directly; device arrays (CUDA backend) are
// read by kernels or mapped into OpenGL, never dereferenced on the host.
enum class MemorySpace { Host, Device };

// Grain state, one entry per grain in the simulation, in the backend's current order (which may
// change: use `id` to follow a grain). SI units.
struct ParticleState {
  std::vector<double> x, y, z;         // position of the centre, m                    (n each)
  std::vector<double> vx, vy, vz;      // velocity, m/s                                (n each)
  std::vector<double> wx, wy, wz;      // angular velocity, rad/s                      (n each)
  std::vector<double> fx, fy, fz;      // total force at the last evaluation incl. gravity, N  (n each)
  std::vector<double> tx, ty, tz;      // total contact torque at the last evaluation, N m      (n each)
  std::vector<double> radius;          // m                                            (n)
  std::vector<double> mass;            // kg                                           (n)
  std::vector<std::int32_t> material;  // index into the scene's materials          (n)
  std::vector<std::int32_t> id;        // stable grain id, 0 … N−1 at creation      (n)
  std::vector<std::int32_t> contacts;  // contacts at the last force evaluation (grains + walls)  (n)

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Keep only the grains whose `keep` flag is set, preserving their order.
  void compact(const std::vector<char>& keep);
};

// Every array of `s`, as bytes (checkpoints); get_state throws std::runtime_error when the bytes are cut
// short or the arrays differ in length.
void put_state(ByteWriter& out, const ParticleState& s);
void get_state(ByteReader& in, ParticleState& s);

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

// The type of a resident view's real arrays: the backend's precision.
enum class ScalarType { Float64, Float32 };

// Read-only view of the state where the backend keeps it, with no copy: the CPU backend's host arrays
// (double), or the CUDA backend's device arrays in its precision (float or double). For code that runs
// its own kernels or loops on the state without a round trip through the host — a user's analysis, a
// coupling, a renderer of its own. Valid like ParticleView (until the next step or change of grain
// count); the backend has finished writing the arrays when it returns the view. The CUDA backend works
// on a stream of its own that does not wait for others: finish your reads (synchronise your stream)
// before the next call that changes the state (advance, a command). Positions in m, SI throughout;
// arrays in the backend's current order (use `id`).
struct ResidentView {
  MemorySpace space = MemorySpace::Host;
  ScalarType scalar = ScalarType::Float64;
  std::size_t count = 0;
  const void *x = nullptr, *y = nullptr, *z = nullptr;
  const void *vx = nullptr, *vy = nullptr, *vz = nullptr;
  const void *wx = nullptr, *wy = nullptr, *wz = nullptr;
  const void *fx = nullptr, *fy = nullptr, *fz = nullptr;
  const void *radius = nullptr, *mass = nullptr;
  const std::int32_t *material = nullptr, *id = nullptr, *contacts = nullptr;

  // A real array as T (float or double); throws std::logic_error when T is not the view's scalar type.
  template <class T>
  const T* as(const void* field) const {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8, "float or double");
    if ((sizeof(T) == 8) != (scalar == ScalarType::Float64)) throw_scalar_mismatch(sizeof(T) == 8 ? "double" : "float");
    return static_cast<const T*>(field);
  }

 private:
  [[noreturn]] void throw_scalar_mismatch(const char* asked) const;
};

// The resident view of a host view (what the CPU backend keeps: double, host memory).
ResidentView resident_view_of(const ParticleView& v);

// View of a host-side state.
ParticleView make_host_view(const ParticleState& s);

// Grains [first, first + count) of host view `v` (one replica's part of a view of several).
ParticleView slice_of(const ParticleView& v, std::size_t first, std::size_t count);

// A copy of host view `v` (torques, which a view does not carry, are zero).
ParticleState copy_of(const ParticleView& v);

// The state's arrays as the shared per-grain routines take them (no rebuild references or reset flags,
// which the state does not hold).
inline GrainArrays<double> grain_arrays(ParticleState& s) {
  GrainArrays<double> g;
  g.n = static_cast<int>(s.size());
  g.x = s.x.data(), g.y = s.y.data(), g.z = s.z.data();
  g.vx = s.vx.data(), g.vy = s.vy.data(), g.vz = s.vz.data();
  g.wx = s.wx.data(), g.wy = s.wy.data(), g.wz = s.wz.data();
  g.fx = s.fx.data(), g.fy = s.fy.data(), g.fz = s.fz.data();
  g.tx = s.tx.data(), g.ty = s.ty.data(), g.tz = s.tz.data();
  g.radius = s.radius.data(), g.mass = s.mass.data();
  g.material = s.material.data(), g.id = s.id.data(), g.contacts = s.contacts.data();
  return g;
}

}  // namespace sg
