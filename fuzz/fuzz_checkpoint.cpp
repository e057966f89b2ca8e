// libFuzzer target: any bytes as a run's checkpoint.sgc, read as `sandglass run --resume` reads one and
// restored into a run of its scene. The harness first recomputes the header's length and hash
// (seal_checkpoint), so that a mutation reaches the checks behind the hash. Each input is read and
// refused with std::runtime_error naming the file, or accepted; an accepted checkpoint of one of the
// harness's scenes is restored into a new Simulation of that scene (std::runtime_error, or restored),
// which then runs two steps. Anything else is a bug.
//
// SANDGLASS_FUZZ_SEEDS=DIR: before fuzzing, write the seed checkpoints into DIR (tools/fuzz.sh): the
// scenes below saved at several moments (before the outlet opens, mid-discharge, with statistics and
// with three replicas), by this build, so that they pass the build check.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/scene/replicas.h"
#include "core/scene/scene_loader.h"
#include "core/sim/checkpoint.h"
#include "core/sim/run_output.h"
#include "core/version.h"

namespace {

// tests/data/scenes/small_hopper.toml made small and fast to build and to step (and its checkpoints
// small: 20 to 40 kB): 30 grains in a hopper 40 mm wide and 60 mm high, the outlet opening at 0.01 s,
// statistics from 0.005 s after, deleting what discharges, to 0.05 s.
std::string fuzz_hopper() {
  std::string text;
  if (!sg::read_whole_file(SANDGLASS_FUZZ_SCENE, text)) throw std::runtime_error("cannot read " SANDGLASS_FUZZ_SCENE);
  const auto set = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error(SANDGLASS_FUZZ_SCENE ": no \"" + from + "\" in it");
    text.replace(at, from.size(), to);
  };
  set("count = 500", "count = 30");
  set("width = 0.08", "width = 0.04");
  set("height = 0.2", "height = 0.06");
  set("outlet_width = 0.024", "outlet_width = 0.012");
  set("settle_time = 0.15", "settle_time = 0.01\ndischarge = \"delete\"");
  set("end_time = 0.4", "end_time = 0.05");
  set("snapshot_every = 0.1", "snapshot_every = 0.01");
  set("steady_after = 0.1", "steady_after = 0.005");
  return text + "\n[statistics]\nsample_every = 0.002\n";
}
const std::string kHopper = fuzz_hopper();
const std::string kReplicas = kHopper + "\n[replicas]\nseeds = [3, 4, 5]\noutlet_width = [0.012, 0.010, 0.016]\n";

struct KnownScene {
  std::vector<sg::Scene> replicas;
};

std::vector<sg::Scene> scenes_of(const std::string& text) {
  const sg::Scene s = sg::load_scene_string(text, "fuzz.toml").scene;
  return s.replicas.count > 0 ? sg::replica_scenes(s) : std::vector<sg::Scene>{s};
}

const std::map<std::string, KnownScene>& known() {
  static const std::map<std::string, KnownScene> scenes = {{kHopper, {scenes_of(kHopper)}},
                                                           {kReplicas, {scenes_of(kReplicas)}}};
  return scenes;
}

sg::BackendOptions one_thread() {
  sg::BackendOptions o;
  o.threads = 1;
  return o;
}

const std::string& work_dir() {
  static const std::string dir = "/tmp/sandglass_fuzz_checkpoint_" + std::to_string(getpid());
  return dir;
}

// Each output of a run of `replicas` (no snapshot files: the harness writes nothing per input).
struct Outputs {
  std::vector<std::unique_ptr<sg::RunOutput>> owned;
  std::vector<sg::RunOutput*> all;
  Outputs(sg::Simulation& sim, bool resuming) {
    for (int r = 0; r < sim.replica_count(); ++r) {
      owned.push_back(std::make_unique<sg::RunOutput>(work_dir() + "/r" + std::to_string(r), sim, false, r, resuming));
      all.push_back(owned.back().get());
    }
  }
};

void write_seeds(const std::string& dir) {
  std::filesystem::create_directories(dir);
  int n = 0;
  for (const auto& [text, scene] : known())
    for (double at : {0.0, 0.008, 0.02}) {
      sg::Simulation sim(scene.replicas, "cpu", one_thread());
      Outputs out(sim, false);
      sim.run_until(at);
      sg::CheckpointRecipe r;
      r.build = sg::sandglass_version();
      r.scene_source = "fuzz.toml", r.scene_text = text, r.run_flags = "backend=cpu\nthreads=1\n";
      r.run_id = "00000000fuzz0000";
      sg::write_checkpoint(dir + "/seed_" + std::to_string(n++) + ".sgc", r, sim,
                           std::vector<const sg::RunOutput*>(out.all.begin(), out.all.end()));
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::filesystem::create_directories(work_dir());
  const char* seeds = std::getenv("SANDGLASS_FUZZ_SEEDS");
  if (seeds && *seeds) write_seeds(seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  sg::seal_checkpoint(bytes);
  const std::string path = work_dir() + "/input.sgc";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  try {
    const sg::Checkpoint c = sg::read_checkpoint(path);
    const auto scene = known().find(c.recipe.scene_text);
    if (scene == known().end()) return 0;
    sg::Simulation sim(scene->second.replicas, "cpu", one_thread());
    Outputs out(sim, true);
    sg::restore_checkpoint(c, sim, out.all);
    sim.run_until(c.recipe.time + 2 * c.recipe.dt);
  } catch (const std::runtime_error&) {
    // refused with its reason
  }
  return 0;
}
