// The helpers of replica_runs.h.
#include "support/replica_runs.h"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

#include "core/scene/hopper_builder.h"
#include "support/scene_samples.h"

namespace sg::test {

Scene hopper_replica(int count, double outlet, std::uint64_t seed, double spacing) {
  // By default a nearly touching staggered lattice (1.05 d: a jitter of ±0.0125 d, so that seeds
  // differ), so that grains press on each other and the walls from the start and the first fall
  // through the outlet within a few thousand steps.
  std::string text = edited(kUnnamedHopper, "count = 60", "count = " + std::to_string(count));
  text = edited(text, "wall_material = \"perspex\"\n",
                "wall_material = \"perspex\"\nfill_spacing = " + std::to_string(spacing) +
                    "\nfill_lattice = \"staggered\"\n");
  Scene s = load(text);
  s.walls[s.outlet_wall].slot_half_width = 0.5 * outlet;
  s.hopper->outlet_width = outlet;
  double top_z = 0;
  if (!refill_hopper(s, seed, top_z)) throw std::runtime_error("the test hopper's fill does not fit");
  return s;
}

std::vector<Scene> three_hopper_replicas() {
  return {hopper_replica(300, 0.012, 11), hopper_replica(170, 0.010, 12), hopper_replica(280, 0.016, 13)};
}

ParticleView replica_view(Backend& b, int r) {
  const std::size_t first = b.replica_first(r);
  return slice_of(b.host_view(), first, b.replica_first(r + 1) - first);
}

::testing::AssertionResult same_bits_by_id(const ParticleView& a, const ParticleView& b) {
  if (a.count != b.count) return ::testing::AssertionFailure() << "counts " << a.count << " vs " << b.count;
  std::map<int, std::size_t> at;
  for (std::size_t j = 0; j < b.count; ++j) at[b.id[j]] = j;
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"};
  const double* fa[] = {a.x, a.y, a.z, a.vx, a.vy, a.vz, a.wx, a.wy, a.wz, a.fx, a.fy, a.fz};
  const double* fb[] = {b.x, b.y, b.z, b.vx, b.vy, b.vz, b.wx, b.wy, b.wz, b.fx, b.fy, b.fz};
  std::size_t differ = 0;
  std::string first;
  for (std::size_t i = 0; i < a.count; ++i) {
    const auto found = at.find(a.id[i]);
    if (found == at.end()) return ::testing::AssertionFailure() << "grain id " << a.id[i] << " is missing";
    const std::size_t j = found->second;
    bool same = a.contacts[i] == b.contacts[j];
    for (int f = 0; f < 12 && same; ++f) {
      same = std::memcmp(fa[f] + i, fb[f] + j, sizeof(double)) == 0;
      if (!same && first.empty())
        first = std::string("grain id ") + std::to_string(a.id[i]) + ", " + names[f] + ": " + std::to_string(fa[f][i]) +
                " vs " + std::to_string(fb[f][j]);
    }
    if (!same && first.empty()) first = "grain id " + std::to_string(a.id[i]) + ": contacts";
    differ += !same;
  }
  if (differ == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differ << " of " << a.count << " grains differ; the first: " << first;
}

Scene nudged_by_one_ulp(const Scene& s) {
  Scene nudged = s;
  for (auto& g : nudged.grains) g.position.x = std::nextafter(g.position.x, 1.0);
  return nudged;
}

ReplicaRuns::ReplicaRuns(const std::string& kind, const std::vector<Scene>& scenes, const BackendOptions& opt)
    : batch(make_backend(kind, scenes, opt)) {
  for (const Scene& s : scenes) alone.push_back(make_backend(kind, s, opt));
}

}  // namespace sg::test
