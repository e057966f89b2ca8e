#include "apps/sandglass/run_checkpoints.h"

#include <algorithm>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "apps/sandglass/run_identity.h"
#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/replicas.h"
#include "core/scene/run_limits.h"
#include "core/scene/time_step.h"
#include "core/sim/run_checks.h"
#include "core/study/study_geometry.h"
#include "core/version.h"

namespace sg::app {

namespace {

constexpr char kEmbeddedSource[] = "<embedded hopper_default.toml>";

bool same_fill(const std::vector<ExplicitGrain>& a, const std::vector<ExplicitGrain>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].radius != b[i].radius) return false;
  return true;
}

std::uint64_t parse_seed(const std::string& seed_text) {
  if (!is_seed_text(seed_text)) throw std::runtime_error("--seed " + seed_text + ": " + kSeedRule);
  return std::stoull(seed_text);
}

// --seed: fill the hopper again with the given seed. Where the seed would change nothing (a particles
// scene lists its grains; a fill without jitter, fill_spacing = 1, of one size, deleting what
// discharges) say so rather than ignore the flag.
void reseed(Scene& scene, const std::string& seed_text) {
  const std::string flag = "--seed " + seed_text;
  const std::uint64_t seed = parse_seed(seed_text);
  if (!scene.hopper)
    throw std::runtime_error(flag + ": " + scene.source_path +
                             " is a particles scene (its grains are listed); --seed applies to hopper and silo scenes");
  double top_z = 0;
  if (!refill_hopper(scene, seed, top_z))
    throw std::runtime_error(flag + ": the fill of " + scene.source_path + " needs a rain column " +
                             std::to_string(top_z) + " m high, above the hopper");
  Scene other = scene;
  refill_hopper(other, seed + 1, top_z);
  if (!same_fill(scene.grains, other.grains)) return;
  const std::string why = ": the fill of " + scene.source_path +
                          " is the same for every seed (no jitter at fill_spacing = 1, and one grain size)";
  if (scene.hopper->discharge == HopperSpec::Discharge::Delete)
    throw std::runtime_error(flag + why + ", and discharged grains are deleted: every seed gives the same run");
  std::fprintf(stderr, "warning: %s%s; only where recycled grains go in changes\n", flag.c_str(), why.c_str());
}

void set_outlet(Scene& scene, const std::string& text) {
  if (!scene.hopper || scene.outlet_wall < 0)
    throw std::runtime_error("--outlet " + text + ": " + scene.source_path + " has no outlet");
  const std::vector<double> w = parse_outlet_widths(text, scene.hopper->sizes.largest(), "--outlet");
  if (w.size() != 1) throw std::runtime_error("--outlet " + text + ": give one width");
  const double span = scene.hopper->width;
  if (!(w[0] < span))
    throw std::runtime_error("--outlet " + text + ": the outlet must be narrower than the hopper (" +
                             std::to_string(span) + " m)");
  set_outlet_width(scene, w[0]);
}

// The flags a checkpoint records, one "key=value" per line; `refill` says whether --seed filled the
// hopper again (a plain run) or only seeds the recycling (a run --from a saved fill).
std::string flags_text(const RunArgs& a, bool refill) {
  std::ostringstream s;
  char t[40];
  s << "backend=" << a.backend << "\nprecision=" << a.precision << "\nthreads=" << a.threads
    << "\nsnapshots=" << (a.snapshots ? 1 : 0) << "\nrefill=" << (refill ? 1 : 0) << "\n";
  if (a.time) std::snprintf(t, sizeof t, "%.17g", *a.time), s << "time=" << t << "\n";
  if (a.seed) s << "seed=" << *a.seed << "\n";
  if (a.replicas) s << "replicas=" << *a.replicas << "\n";
  if (a.outlet) s << "outlet=" << *a.outlet << "\n";
  if (a.checkpoint_every) s << "checkpoint_every=" << *a.checkpoint_every << "\n";
  return s.str();
}

RunArgs parse_flags(const std::string& text, const std::string& path, bool& refill) {
  RunArgs a;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    const std::string key = line.substr(0, eq), value = eq == std::string::npos ? "" : line.substr(eq + 1);
    try {
      if (key == "backend") a.backend = value;
      else if (key == "precision") a.precision = value;
      else if (key == "threads") a.threads = std::stoi(value);
      else if (key == "snapshots") a.snapshots = value == "1";
      else if (key == "refill") refill = value == "1";
      else if (key == "time") a.time = std::stod(value);
      else if (key == "seed") a.seed = value;
      else if (key == "replicas") a.replicas = std::stoi(value);
      else if (key == "outlet") a.outlet = value;
      else if (key == "checkpoint_every") a.checkpoint_every = value;
      else throw std::invalid_argument("unknown");
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": the checkpoint's run flags hold \"" + line +
                               "\", which this build does not read");
    }
  }
  return a;
}

// The checkpoint of --resume DIR or --from PATH (a run's folder or the file itself).
Checkpoint read_given(const std::string& flag, const std::string& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool dir = fs::is_directory(where, ec);
  if (flag == "--resume" && !dir)
    throw std::runtime_error("--resume " + where + ": not a folder; give the run's output folder (it holds " +
                             checkpoint_file_name() + ")");
  const std::string path = dir ? where + "/" + checkpoint_file_name() : where;
  if (!fs::exists(path, ec))
    throw std::runtime_error(flag + " " + where + ": no checkpoint (" + path +
                             " is missing: the run wrote none, or was killed before its first)");
  return read_checkpoint(path);
}

void refuse(bool given, const std::string& flag, const std::string& why) {
  if (given) throw std::runtime_error(flag + ": " + why);
}

// Applies the overrides of `a` to the scene, as the run and every later --resume of it do.
void apply_overrides(Scene& scene, const RunArgs& a, bool refill) {
  if (a.time) scene.end_time = *a.time;
  if (a.seed) {
    if (refill) reseed(scene, *a.seed);
    else scene.seed = parse_seed(*a.seed);
  }
  if (a.outlet) set_outlet(scene, *a.outlet);
  if (a.replicas) set_replica_count(scene, *a.replicas);
  if (a.checkpoint_every) {
    std::string why;
    const auto c = parse_checkpoint_cadence(*a.checkpoint_every, why);
    if (!c) throw std::runtime_error("--checkpoint-every " + *a.checkpoint_every + ": " + why);
    scene.checkpoint_every = *c;
  }
}

// Every check of the scene that `sandglass check` makes (core/sim/run_checks.h, exit 2 on failure),
// then the run's frame cadence, before anything is allocated for it.
CheckedRun refuse_unbounded(const Scene& scene, const RunArgs& a) {
  CheckedRun checked = check_run(scene, a.snapshots);
  const TimeStepReport& ts = checked.time_step;
  const double every = a.every > 0 ? a.every : (a.movie.empty() ? 0.0 : 1.0 / a.fps);
  char why[256] = "";
  if (every > 0 && every < ts.dt)
    std::snprintf(why, sizeof why, "%.3g s is shorter than a time step (dt = %.3g s): give at least dt", every, ts.dt);
  else if (every > 0 && scene.end_time / every > 1e5)
    std::snprintf(why, sizeof why, "%.3g frames over the %.3g s run, more than 1e5: take a longer interval",
                  scene.end_time / every, scene.end_time);
  char flag[64];
  std::snprintf(flag, sizeof flag, "--every %.3g: ", every);
  if (*why) throw std::runtime_error(flag + std::string(why));
  return checked;
}

// The run's files against the free space where they go: refused when they cannot fit, a warning when
// they would take more than half of it.
void check_disk_space(const std::string& out, double bytes) {
  const double free = free_disk_bytes(out);
  if (free < 0) return;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  char m[512];
  std::snprintf(m, sizeof m,
                "%s: the run would write about %.3g GiB, and the file system there has %.3g GiB free: free some "
                "space, write fewer snapshots (output.snapshot_every, --no-snapshots) or give another --out",
                out.c_str(), bytes / gib, free / gib);
  if (bytes > free) throw std::runtime_error(m);
  if (bytes > 0.5 * free)
    std::fprintf(stderr, "warning: %s: the run will write about %.3g GiB, more than half the %.3g GiB free there\n",
                 out.c_str(), bytes / gib, free / gib);
}

}  // namespace

bool is_seed_text(const std::string& t) {
  return !t.empty() && t.size() <= 19 && t.find_first_not_of("0123456789") == std::string::npos;
}

RunStart prepare_run(const RunArgs& given) {
  RunStart s;
  s.started = std::chrono::steady_clock::now();
  FolderRun folder;  // the summary.json beside the checkpoint of --resume or --from
  s.args = given;
  bool refill = true;
  refuse(!given.resume.empty() && !given.from.empty(), "--resume", "give --resume or --from, not both");
  if (!given.resume.empty()) {
    const std::string why = "--resume continues the run as it was started; only --threads and --checkpoint-every "
                            "may be given (start a changed run from the checkpoint with --from)";
    refuse(!given.scene.empty(), "--resume " + given.scene, why);
    refuse(given.backend != "auto", "--backend", why);
    refuse(given.time.has_value(), "--time", why);
    refuse(given.seed.has_value(), "--seed", why);
    refuse(given.replicas.has_value(), "--replicas", why);
    refuse(!given.precision.empty(), "--precision", why);
    refuse(!given.out.empty(), "--out", why + "; the outputs stay in the run's folder");
    refuse(given.outlet.has_value(), "--outlet", why);
    refuse(!given.frames.empty() || !given.movie.empty(), "--frames/--movie", why);
    refuse(!given.snapshots, "--no-snapshots", why);
    refuse(given.overwrite, "--overwrite", why);
    std::error_code ec;
    folder = std::filesystem::is_directory(given.resume, ec) ? read_folder_run(given.resume) : FolderRun{};
    s.out = given.resume;
    if (folder.completed() && !std::filesystem::exists(given.resume + "/" + checkpoint_file_name(), ec)) {
      s.complete = true, s.complete_time = folder.simulated_time;
      return s;
    }
    s.checkpoint = read_given("--resume", given.resume);
    s.args = parse_flags(s.checkpoint->recipe.run_flags, s.checkpoint->path, refill);
    s.args.resume = given.resume;
    if (given.threads > 0) s.args.threads = given.threads;
    if (given.checkpoint_every) s.args.checkpoint_every = given.checkpoint_every;
    s.resume = true;
  } else if (!given.from.empty()) {
    refuse(!given.scene.empty(), "--from " + given.from,
           "the run takes the checkpoint's scene; change it with --outlet, --seed and --time");
    refuse(given.replicas.has_value(), "--replicas", "a run --from a checkpoint has the checkpoint's replicas");
    s.checkpoint = read_given("--from", given.from);
    std::error_code ec;
    if (std::filesystem::is_directory(given.from, ec)) folder = read_folder_run(given.from);
    bool saved_refill = true;
    const RunArgs saved = parse_flags(s.checkpoint->recipe.run_flags, s.checkpoint->path, saved_refill);
    s.args.replicas = saved.replicas;
    if (!given.outlet) s.args.outlet = saved.outlet;
    if (!given.seed) s.args.seed = saved.seed;
    refill = false;  // the grains are the checkpoint's
  }
  refuse(given.outlet.has_value() && given.from.empty(), "--outlet", "needs --from (the scene sets a run's outlet)");
  if (s.checkpoint) {
    s.scene_text = s.checkpoint->recipe.scene_text, s.scene_source = s.checkpoint->recipe.scene_source;
  } else if (given.scene.empty()) {
    s.scene_text = embedded_default_scene(), s.scene_source = kEmbeddedSource;
  } else {
    s.scene_source = given.scene;
    if (!read_whole_file(given.scene, s.scene_text))
      throw SceneError({given.scene + ": cannot open the scene file (" + std::string(std::strerror(errno)) + ")"});
  }
  s.loaded = load_scene_string(s.scene_text, s.scene_source);
  for (const auto& w : s.loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  apply_overrides(s.loaded.scene, s.args, refill);
  s.run_id = s.resume ? s.checkpoint->recipe.run_id : new_run_id();
  if (s.resume) {
    refuse_other_run(folder, *s.checkpoint, s.loaded.scene.name);
    if (folder.completed()) s.complete = true, s.complete_time = folder.simulated_time;
  } else if (s.checkpoint && folder.present && folder.run_id == s.checkpoint->recipe.run_id &&
             folder.simulated_time > s.checkpoint->recipe.time + 0.5 * s.checkpoint->recipe.dt) {
    std::fprintf(stderr,
                 "warning: --from %s: its checkpoint holds t = %.6g s (step %llu), but the run there went on to "
                 "t = %.6g s (%s): this run starts from the earlier moment\n",
                 given.from.c_str(), s.checkpoint->recipe.time,
                 static_cast<unsigned long long>(s.checkpoint->recipe.step), folder.simulated_time,
                 folder.file.c_str());
  }
  s.args.scene = s.checkpoint ? "" : given.scene;
  s.refill = refill;
  if (!given.from.empty() && !(s.loaded.scene.end_time > s.checkpoint->recipe.time))
    throw std::runtime_error("--from " + given.from + ": the run would end at " +
                             std::to_string(s.loaded.scene.end_time) + " s, not after the checkpoint's t = " +
                             std::to_string(s.checkpoint->recipe.time) + " s; give a later --time");
  const CheckedRun checked = refuse_unbounded(s.loaded.scene, s.args);
  if (s.out.empty()) s.out = given.out.empty() ? "sandglass-output/" + s.loaded.scene.name : given.out;
  s.args.out = s.out;
  if (!s.resume) check_disk_space(s.out, checked.output_bytes);
  return s;
}

void start_from_checkpoint(const RunStart& start, Simulation& sim, const std::vector<RunOutput*>& outputs) {
  if (!start.checkpoint) return;
  if (start.resume) {
    restore_checkpoint(*start.checkpoint, sim, outputs);
    return;
  }
  ByteReader in(start.checkpoint->simulation_state, "checkpoint " + start.checkpoint->path);
  sim.continue_from(in);
}

// The lines of a run's start that --resume and --from add, and where its checkpoints go.
void print_start(const RunStart& rs, Simulation& sim, const RunCheckpoints& checkpoints) {
  const double now = static_cast<double>(sim.steps()) * sim.scene().dt;
  if (rs.resume)
    std::printf("resumed      from %s at t = %.6g s (step %llu)\n", rs.checkpoint->path.c_str(), now,
                static_cast<unsigned long long>(sim.steps()));
  else if (rs.checkpoint)
    std::printf("started      from the state of %s at t = %.6g s (step %llu; its grains and springs; this run's "
                "walls)\n",
                rs.checkpoint->path.c_str(), now, static_cast<unsigned long long>(sim.steps()));
  std::printf("checkpoint   %s, %s\n", checkpoints.path().c_str(), checkpoints.cadence().c_str());
}

std::string steps_run(std::uint64_t first_step, std::uint64_t last_step) {
  const unsigned long long run = last_step - std::min(first_step, last_step);
  std::string text = std::to_string(run) + " steps";
  if (first_step > 0) text += " (steps " + std::to_string(first_step) + " to " + std::to_string(last_step) + ")";
  return text;
}

RunCheckpoints::RunCheckpoints(const RunStart& start, Simulation& sim, std::vector<const RunOutput*> outputs)
    : cadence_(sim.backend().writes_checkpoints() ? start.loaded.scene.checkpoint_every : CheckpointCadence{0, 0}),
      supported_(sim.backend().writes_checkpoints()),
      sim_(sim),
      outputs_(std::move(outputs)),
      path_(start.out + "/" + checkpoint_file_name()),
      last_wall_(std::chrono::steady_clock::now()),
      started_(start.started),
      wall_before_(start.resume ? start.checkpoint->recipe.wall_seconds : 0.0) {
  RunArgs recorded = start.args;
  // The backend that runs, as the flags name it ("auto" would pick again, perhaps another): the
  // backend's name is "cpu", "cuda-float" or "cuda-double", the flags' --backend cuda --precision P.
  const std::string ran = sim.backend().name();
  recorded.backend = ran.rfind("cuda-", 0) == 0 ? "cuda" : ran;
  if (recorded.backend == "cuda") recorded.precision = ran.substr(5);
  recipe_.build = sandglass_version();
  recipe_.scene_source = start.scene_source, recipe_.scene_text = start.scene_text;
  recipe_.run_flags = flags_text(recorded, start.refill);
  recipe_.run_id = start.run_id;
  const double now = static_cast<double>(sim.steps()) * sim.scene().dt;
  if (cadence_.simulated > 0) next_simulated_ = next_simulated_after(now);
}

double RunCheckpoints::next_simulated_after(double now) const {
  // A step lands within half a step of a due time, on either side: the one it stands for is done.
  const double half_step = 0.5 * sim_.scene().dt;
  return (std::floor((now + half_step) / cadence_.simulated) + 1) * cadence_.simulated;
}

double RunCheckpoints::at_slice_end() {
  if (!(cadence_.simulated > 0)) return std::numeric_limits<double>::infinity();
  const double now = static_cast<double>(sim_.steps()) * sim_.scene().dt;
  if (now >= next_simulated_ - 0.5 * sim_.scene().dt) {
    write(false);
    next_simulated_ = next_simulated_after(now);
  }
  return next_simulated_;
}

void RunCheckpoints::poll() {
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_wall_).count();
  if (cadence_.simulated > 0) at_slice_end();
  else if (cadence_.wall > 0 && waited >= cadence_.wall) write(false);
}

bool RunCheckpoints::write(bool always) {
  if (!supported_ || (cadence_.never() && !always)) return false;
  bool done = false;
  try {
    recipe_.wall_seconds = wall_seconds();
    write_checkpoint(path_, recipe_, sim_, outputs_);
    done = true, ++written_;
    last_written_time_ = static_cast<double>(sim_.steps()) * sim_.scene().dt;
  } catch (const std::runtime_error& e) {
    // A full disk must not end a long run: it goes on, and the next checkpoint tries again.
    std::fprintf(stderr, "warning: checkpoint not written: %s\n", e.what());
  }
  last_wall_ = std::chrono::steady_clock::now();
  return done;
}

void RunCheckpoints::write_final() {
  const double now = static_cast<double>(sim_.steps()) * sim_.scene().dt;
  if (last_written_time_ == now || write(false)) return;
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return;
  if (std::filesystem::remove(path_, ec))
    std::fprintf(stderr, "note: removed %s: no checkpoint of the run's end was written (%s), and that one is older\n",
                 path_.c_str(), supported_ && !cadence_.never() ? "see the warning above" : "checkpoints are off");
  else
    std::fprintf(stderr, "warning: %s is older than the run's end and cannot be removed (%s); do not --resume it\n",
                 path_.c_str(), ec.message().c_str());
}

double RunCheckpoints::wall_seconds() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

std::string RunCheckpoints::cadence() const {
  if (!supported_) return "none: the " + sim_.backend().name() + " backend does not write checkpoints";
  return describe(cadence_);
}

}  // namespace sg::app
