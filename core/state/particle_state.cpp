#include "core/state/particle_state.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/io/byte_stream.h"

namespace sg {

namespace {
template <class F>
void for_each_array(ParticleState& s, F&& f) {
  for (auto* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz, &s.fx, &s.fy, &s.fz, &s.tx, &s.ty, &s.tz,
                  &s.radius, &s.mass})
    f(*a);
  for (auto* a : {&s.material, &s.id, &s.contacts}) f(*a);
}

template <class T>
void compact_array(std::vector<T>& a, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (keep[i]) a[out++] = a[i];
  a.resize(out);
}
}  // namespace

void put_state(ByteWriter& out, const ParticleState& s) {
  for_each_array(const_cast<ParticleState&>(s), [&out](const auto& a) { out.put(a); });
}

void get_state(ByteReader& in, ParticleState& s) {
  for_each_array(s, [&in](auto& a) { in.get(a); });
  for_each_array(s, [&in, n = s.x.size()](auto& a) { in.expect(a.size(), n, "values in an array of the grains"); });
}

void ParticleState::resize(std::size_t n) {
  for_each_array(*this, [n](auto& a) { a.resize(n, {}); });
}

void ParticleState::compact(const std::vector<char>& keep) {
  for_each_array(*this, [&keep](auto& a) { compact_array(a, keep); });
}

ParticleView make_host_view(const ParticleState& s) {
  ParticleView v;
  v.space = MemorySpace::Host;
  v.count = s.size();
  v.x = s.x.data();
  v.y = s.y.data();
  v.z = s.z.data();
  v.vx = s.vx.data();
  v.vy = s.vy.data();
  v.vz = s.vz.data();
  v.wx = s.wx.data();
  v.wy = s.wy.data();
  v.wz = s.wz.data();
  v.fx = s.fx.data();
  v.fy = s.fy.data();
  v.fz = s.fz.data();
  v.radius = s.radius.data();
  v.mass = s.mass.data();
  v.material = s.material.data();
  v.id = s.id.data();
  v.contacts = s.contacts.data();
  return v;
}

ParticleView slice_of(const ParticleView& v, std::size_t first, std::size_t count) {
  if (first + count > v.count) throw std::out_of_range("slice_of: grains beyond the view");
  ParticleView s = v;
  s.count = count;
  for (const double** p :
       {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz, &s.fx, &s.fy, &s.fz, &s.radius, &s.mass})
    if (*p) *p += first;
  for (const std::int32_t** p : {&s.material, &s.id, &s.contacts})
    if (*p) *p += first;
  return s;
}

ResidentView resident_view_of(const ParticleView& v) {
  ResidentView r;
  r.space = v.space;
  r.scalar = ScalarType::Float64;
  r.count = v.count;
  r.x = v.x, r.y = v.y, r.z = v.z, r.vx = v.vx, r.vy = v.vy, r.vz = v.vz, r.wx = v.wx, r.wy = v.wy, r.wz = v.wz;
  r.fx = v.fx, r.fy = v.fy, r.fz = v.fz, r.radius = v.radius, r.mass = v.mass;
  r.material = v.material, r.id = v.id, r.contacts = v.contacts;
  return r;
}

void ResidentView::throw_scalar_mismatch(const char* asked) const {
  throw std::logic_error(std::string("ResidentView: asked for ") + asked + " arrays, but the backend keeps " +
                         (scalar == ScalarType::Float64 ? "double" : "float") + " (check ResidentView::scalar)");
}

ParticleState copy_of(const ParticleView& v) {
  ParticleState s;
  s.resize(v.count);
  const std::size_t n = v.count;
  auto copy = [n](auto* dst, const auto* src) { std::copy(src, src + n, dst); };
  copy(s.x.data(), v.x), copy(s.y.data(), v.y), copy(s.z.data(), v.z);
  copy(s.vx.data(), v.vx), copy(s.vy.data(), v.vy), copy(s.vz.data(), v.vz);
  copy(s.wx.data(), v.wx), copy(s.wy.data(), v.wy), copy(s.wz.data(), v.wz);
  copy(s.fx.data(), v.fx), copy(s.fy.data(), v.fy), copy(s.fz.data(), v.fz);
  copy(s.radius.data(), v.radius), copy(s.mass.data(), v.mass);
  copy(s.material.data(), v.material), copy(s.id.data(), v.id), copy(s.contacts.data(), v.contacts);
  return s;
}

}  // namespace sg
