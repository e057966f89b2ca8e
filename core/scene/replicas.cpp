#include "core/scene/replicas.h"

#include <sstream>
#include <stdexcept>

#include "core/scene/hopper_builder.h"

namespace sg {

namespace {
constexpr int kMaxReplicas = 65536;

std::string outlet_key(const Scene& s) { return s.silo ? "outlet_diameter" : "outlet_width"; }
}  // namespace

void read_replicas_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("replicas");
  if (!t) return;
  TomlReader r(*t, "replicas", top.diagnostics());
  ReplicaSpec& rs = s.replicas;
  rs.line = r.table_line();
  // A hopper or silo whose [hopper] or [grains] has errors has no HopperSpec: those errors are
  // reported already, and the replicas cannot be judged without it.
  if (!s.hopper && s.type == Scene::Type::Hopper) return;
  if (!s.hopper) {
    r.require(false, "count",
              "[replicas] applies to hopper and silo scenes (a particles scene lists its grains: every replica "
              "would be the same)");
    return;
  }
  const std::string okey = outlet_key(s);
  const long long count = r.integer("count", 0);
  const std::vector<long long> seeds = r.integer_list("seeds");
  const std::vector<double> outlets = r.number_list(okey, {}, "m");
  const std::vector<long long> grains = r.integer_list("grain_count");
  r.finish();
  // The count: given, or the length of the lists.
  int n = static_cast<int>(count);
  const std::vector<std::pair<std::string, std::size_t>> lists = {
      {"seeds", seeds.size()}, {okey, outlets.size()}, {"grain_count", grains.size()}};
  if (!r.has("count"))
    for (const auto& [key, size] : lists)
      if (size > 0 && n == 0) n = static_cast<int>(size);
  if (!r.has("count") && n == 0) {
    r.require(false, "count", "missing; the number of replicas (or one of seeds, " + okey + ", grain_count)");
    return;
  }
  r.require(count >= 0 && count <= kMaxReplicas && n >= 1, "count",
            "must be in [1, " + std::to_string(kMaxReplicas) + "]");
  for (const auto& [key, size] : lists)
    r.require(size == 0 || static_cast<int>(size) == n, key,
              "has " + std::to_string(size) + " entries; give one per replica (" + std::to_string(n) + ")");
  for (long long v : seeds) r.require(v >= 0, "seeds", "must be ≥ 0");
  for (double v : outlets)
    r.require(v > 0 && v < s.hopper->width, okey,
              "must be > 0 m and smaller than the " + std::string(s.silo ? "silo.diameter" : "hopper.width"));
  for (long long v : grains) r.require(v >= 1 && v <= 200000000, "grain_count", "must be in [1, 2e8]");
  rs.count = std::max(1, std::min(n, kMaxReplicas));
  for (long long v : seeds) rs.seeds.push_back(static_cast<std::uint64_t>(std::max(0LL, v)));
  rs.outlet_width = outlets;
  for (long long v : grains) rs.grain_count.push_back(static_cast<int>(std::max(1LL, std::min(v, 200000000LL))));
}

void set_replica_count(Scene& s, int count) {
  const std::string flag = "--replicas " + std::to_string(count);
  if (count < 1 || count > kMaxReplicas)
    throw std::runtime_error(flag + ": give a whole number from 1 to " + std::to_string(kMaxReplicas));
  if (!s.hopper)
    throw std::runtime_error(flag + ": " + s.source_path +
                             " is a particles scene (its grains are listed); replicas apply to hopper and silo scenes");
  ReplicaSpec& rs = s.replicas;
  const std::vector<std::pair<std::string, std::size_t>> lists = {
      {"seeds", rs.seeds.size()}, {outlet_key(s), rs.outlet_width.size()}, {"grain_count", rs.grain_count.size()}};
  for (const auto& [key, size] : lists)
    if (size > 0 && static_cast<int>(size) != count)
      throw std::runtime_error(flag + ": " + s.source_path + ":" + std::to_string(rs.line) + ": replicas." + key +
                               " has " + std::to_string(size) + " entries; give --replicas " + std::to_string(size) +
                               " or list one per replica");
  rs.count = count;
}

std::string replicas_ignored(const Scene& s, const std::string& command) {
  if (s.replicas.count == 0) return "";
  return s.source_path + ":" + std::to_string(s.replicas.line) + ": replicas: ignored: `sandglass " + command +
         "` runs the scene alone (replicas run with `sandglass run`)";
}

std::uint64_t replica_seed(const Scene& s, int r) {
  return s.replicas.seeds.empty() ? s.seed + static_cast<std::uint64_t>(r) : s.replicas.seeds.at(r);
}

std::vector<Scene> replica_scenes(const Scene& scene) {
  const ReplicaSpec& rs = scene.replicas;
  if (rs.count == 0) return {scene};
  std::vector<Scene> out;
  std::vector<std::string> problems;  // every replica whose fill does not fit (the first 10 named)
  int failed = 0;
  out.reserve(rs.count);
  for (int r = 0; r < rs.count; ++r) {
    Scene s = scene;
    s.replicas = ReplicaSpec{};
    HopperSpec& h = *s.hopper;
    if (!rs.outlet_width.empty()) set_outlet_width(s, rs.outlet_width[r]);
    if (!rs.grain_count.empty()) h.grain_count = rs.grain_count[r];
    double top_z = 0;
    if (!refill_hopper(s, replica_seed(scene, r), top_z)) {
      if (++failed > 10) continue;
      std::ostringstream m;
      m << scene.source_path << ":" << rs.line << ": replicas.grain_count: replica " << r
        << ": grains.count = " << h.grain_count << " needs a rain column " << top_z << " m high, and "
        << (scene.silo ? "silo" : "hopper") << ".height is " << h.height
        << " m; raise it or lower replicas.grain_count[" << r << "]";
      problems.push_back(m.str());
      continue;
    }
    if (failed == 0) out.push_back(std::move(s));
  }
  if (failed > 10)
    problems.push_back(scene.source_path + ":" + std::to_string(rs.line) + ": replicas.grain_count: and " +
                       std::to_string(failed - 10) + " more replicas whose fill does not fit");
  if (!problems.empty()) throw SceneError(problems);
  return out;
}

}  // namespace sg
