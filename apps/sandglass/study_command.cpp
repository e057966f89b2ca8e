#include "apps/sandglass/study_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <stdexcept>

#include "apps/sandglass/cli_checks.h"
#include "apps/sandglass/interrupts.h"
#include "apps/sandglass/output_folder.h"
#include "apps/sandglass/progress.h"
#include "apps/sandglass/study_flags.h"
#include "apps/sandglass/study_printout.h"
#include "apps/sandglass/study_ranks.h"
#include "apps/sandglass/study_resume.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/text.h"
#include "core/scene/scene_loader.h"
#include "core/sim/instability_output.h"
#include "core/sim/replica_output.h"
#include "core/sim/run_output.h"
#include "core/study/replica_result.h"
#include "core/study/study_output.h"

namespace sg::app {

namespace {

constexpr int kMaxReplicas = 65536;  // as [replicas] allows
// The steady-state detector compares a first 0.1 s block with at least 4 later ones.
constexpr double kShortestSteadyDischarge = 0.5;  // s

std::string text(double v) { return printf_string("%.4g", v); }

// The scene the outlets are made from, checked for what a study needs.
LoadedScene study_scene(const StudyArgs& a, const std::string& scene_text, const std::string& scene_source) {
  LoadedScene ls = load_scene_string(scene_text, scene_source);
  Scene& s = ls.scene;
  if (!s.hopper)
    throw std::runtime_error("study: " + s.source_path +
                             " is a particles scene; a study needs scene.type = \"hopper\" or \"silo\"");
  if (!s.statistics.enabled)
    throw std::runtime_error("study: " + s.source_path +
                             ": statistics.enabled = false; a study needs the time-averaged fields: remove it");
  if (s.replicas.count > 0)
    ls.warnings.push_back(s.source_path + ":" + std::to_string(s.replicas.line) +
                          ": replicas: ignored: the study makes its own replicas, one per --outlet and seed");
  if (a.time) s.end_time = *a.time;
  const double open = s.hopper->settle_time;
  const std::string time_key = a.time ? "--time " + text(*a.time)
                                      : s.source_path + ": time.end_time = " + text(s.end_time);
  if (!(s.end_time > open + s.steady_after))
    throw std::runtime_error(time_key + " s ends before the fields' window starts (the outlet opens at " +
                             std::string(s.silo ? "silo" : "hopper") + ".settle_time = " + text(open) +
                             " s, flow.steady_after = " + text(s.steady_after) + " s later); give more than " +
                             text(open + s.steady_after) + " s");
  if (s.end_time - open < kShortestSteadyDischarge + 1e-9)
    ls.warnings.push_back(time_key + " s leaves " + text(s.end_time - open) + " s of discharge, less than the " +
                          text(kShortestSteadyDischarge) +
                          " s the steady-state detector needs: every replica will be flagged as not steady");
  return ls;
}

// What a rank's share of the replicas runs with.
struct ShareRun {
  const StudyArgs& args;
  BackendOptions opt;
  std::string out;
  double diameter = 0;                        // the largest grain's, m: names the outlets' folders
  std::vector<std::string> warnings;          // the scene's, into every replica's summary
  bool talk = false;                          // rank 0: the progress bar
  const CommandResume* resume = nullptr;      // --resume: the checkpoint to restore
  CommandCheckpoints* checkpoints = nullptr;  // one process: its checkpoints, and a signal stops it
};

// The replicas of this rank's share (all of them for one process): run, their files written, their
// results kept. `first` is the share's first replica of the whole study; `wall` the rank's run time.
// Returns the signal that stopped it (the replicas' files then hold the state so far), else 0.
int run_share(const ShareRun& run, const std::vector<Scene>& share, std::size_t first, std::size_t total,
              const std::function<void(const std::string&)>& announce, std::vector<ReplicaResult>& results,
              std::string& backend_name, double& work) {
  Simulation sim(share, run.args.backend, run.opt);
  sim.stop_replicas_alone();
  backend_name = sim.backend().name();
  announce(backend_name);
  std::vector<std::unique_ptr<RunOutput>> outputs;
  std::vector<RunOutput*> each;
  for (int r = 0; r < sim.replica_count(); ++r) {
    const std::string dir = run.out + "/" + outlet_label(sim.scene(r).hopper->outlet_width, run.diameter) + "/" +
                            seed_dir_name(sim.scene(r).seed);
    outputs.push_back(std::make_unique<RunOutput>(dir, sim, false, r, run.resume != nullptr));
    each.push_back(outputs.back().get());
  }
  if (run.resume) restore_checkpoint(run.resume->checkpoint, sim, each);
  std::optional<InterruptGuard> interrupts;
  if (CommandCheckpoints* c = run.checkpoints) {
    c->attach(sim, std::vector<const RunOutput*>(each.begin(), each.end()), study_flags_text(run.args, backend_name));
    const double now = static_cast<double>(sim.steps()) * sim.scene().dt;
    if (run.resume)
      std::printf("resumed      from %s at t = %.6g s (step %llu)\n", run.resume->checkpoint.path.c_str(), now,
                  static_cast<unsigned long long>(sim.steps()));
    std::printf("checkpoint   %s, %s\n", c->path().c_str(), c->cadence().c_str());
    std::fflush(stdout);
    interrupts.emplace();
    sim.watch_stop_flag(interrupts->flag());
  }
  const auto start = std::chrono::steady_clock::now();
  ProgressPrinter printer(stderr_is_terminal());
  // Reports every 0.1 s of wall time, so that a checkpoint due by simulated time comes soon after.
  sim.run(
      sim.scene().end_time,
      [&printer, &run](const Progress& p) {
        if (run.talk) printer(p);  // rank 0 only
        if (run.checkpoints) run.checkpoints->poll();
      },
      kCheckpointPollSeconds);
  if (run.talk) printer.finish();
  const int signal = interrupts ? interrupts->signal() : 0;
  if (run.checkpoints) run.checkpoints->write(signal != 0);
  if (signal) sim.finish();
  const double wall = run.checkpoints ? run.checkpoints->wall_seconds()
                                      : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  work = sim.particle_steps();
  results.resize(share.size());
  for (int r = 0; r < sim.replica_count(); ++r) {
    RunSummary& s = results[r].summary;
    s = summarize_run(sim, wall, run.opt.threads, run.warnings, r);
    s.replica = static_cast<int>(first) + r, s.replicas = static_cast<int>(total);  // the study's numbering
    s.interrupted = signal != 0;
    if (run.resume) s.resumed_from = run.resume->checkpoint.recipe.time;
    outputs[r]->write_final(s);
    if (const FieldAccumulator* f = sim.fields(r)) results[r].fields = std::make_unique<FieldAccumulator>(*f);
    results[r].grains_in_hopper = sim.timeseries(r).empty() ? 0 : sim.timeseries(r).back().grains_in_hopper;
  }
  if (signal) {
    std::vector<RunSummary> summaries;
    for (const ReplicaResult& r : results) summaries.push_back(r.summary);
    write_file_atomically(run.out + "/replicas.csv", replicas_csv(summaries));
    std::fprintf(stderr,
                 "interrupted  at t = %.6g s of %.6g: checkpoint %s; each replica's outputs up to then are in "
                 "%s/outlet_*/seed_*/\n"
                 "             continue with: sandglass study --resume %s\n",
                 summaries[0].simulated_time, sim.scene().end_time, run.checkpoints->path().c_str(), run.out.c_str(),
                 run.out.c_str());
  }
  return signal;
}

}  // namespace

void add_study_options(CLI::App& cmd, StudyArgs& a) {
  cmd.add_option("scene", a.scene, "Hopper or silo scene (TOML); omit for the embedded default")
      ->check(CLI::ExistingFile);
  cmd.add_option("--outlet", a.outlets, "Outlet widths: 4d,6d,8d (grain diameters) or metres (needed unless --resume)");
  cmd.add_option("--seeds", a.seeds, "Seeds (fills) per outlet (default 8)")->check(CLI::Range(1, kMaxReplicas));
  cmd.add_option("--first-seed", a.first_seed, "The first seed; outlets run seeds S, S + 1, ... (default 1)");
  cmd.add_option("--time", a.time, "Simulated time of the run, s (default: the scene's)")->check(kPositive);
  cmd.add_option("--profile-heights", a.profile_heights,
                 "Heights of the horizontal profiles above the outlet, units of D0 (default 0,0.25,0.5,1)");
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--precision", a.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--out", a.out, "Output folder (default sandglass-output/<scene>-study)");
  add_resume_options(cmd, "study", a.overwrite, a.resume, a.checkpoint_every, a.given);
}

int study_command(const StudyArgs& given) {
  const auto start = std::chrono::steady_clock::now();
  const StudyRanks ranks;  // one process, or the ranks of `mpirun -n K`
  const bool root = ranks.rank() == 0;
  StudyArgs a = given;
  std::optional<CommandResume> resume;
  std::string scene_text, scene_source;
  // Everything up to the run is the same on every rank, so a bad flag or scene fails on all of them
  // alike: rank 0 reports it, the others leave quietly with the same exit code (main.cpp).
  struct Plan {
    LoadedScene ls;
    std::vector<double> widths, heights;
    std::vector<OutletGeometry> geometry;
    std::vector<Scene> scenes;  // every (outlet, seed) pair, outlet after outlet
    StudyReport report;
    std::string out;
  };
  auto make_plan = [&]() {
    if (!given.resume.empty()) {
      if (ranks.size() > 1)
        throw std::runtime_error("--resume: a study over MPI ranks writes no checkpoints; resume a study in one "
                                 "process (without mpirun)");
      resume = read_command_checkpoint("study", given.resume);
      a = resumed_study(given, *resume);
      scene_text = resume->checkpoint.recipe.scene_text, scene_source = resume->checkpoint.recipe.scene_source;
    } else {
      if (a.outlets.empty())
        throw std::runtime_error("--outlet: give the outlet widths, e.g. --outlet 4d,6d,8d (grain diameters), or "
                                 "--resume DIR to continue a study");
      read_scene_text(a.scene, scene_text, scene_source);
    }
    Plan p{study_scene(a, scene_text, scene_source), {}, {}, {}, {}, {}, {}};
    const Scene& base = p.ls.scene;
    const double d = base.hopper->sizes.largest();
    p.widths = parse_outlet_widths(a.outlets, d, "--outlet");
    p.heights = parse_heights(a.profile_heights);
    const std::uint64_t first = parse_seed(a.first_seed);
    if (p.widths.size() * static_cast<std::size_t>(a.seeds) > kMaxReplicas)
      throw std::runtime_error("--outlet and --seeds: " + std::to_string(p.widths.size()) + " outlets × " +
                               std::to_string(a.seeds) + " seeds exceed the " + std::to_string(kMaxReplicas) +
                               " replicas of one run; give fewer");
    p.out = a.out.empty() ? "sandglass-output/" + base.name + "-study" : a.out;
    StudyReport& report = p.report;
    for (int k = 0; k < a.seeds; ++k) report.seeds.push_back(first + static_cast<std::uint64_t>(k));
    for (double w : p.widths) {
      p.geometry.push_back(plan_outlet_geometry(base, w));
      const OutletGeometry& g = p.geometry.back();
      if (root)
        std::printf("outlet       %s: D0 = %.4g m, hopper %.4g m wide%s, %d grains%s (bed ~%.3g m deep, %.3g D0)\n",
                    outlet_label(w, d).c_str(), w, g.width, g.widened ? " (widened)" : "", g.grains,
                    g.grains_added ? " (added)" : "", g.bed_depth, g.bed_depth / w);
      if (g.widened)
        report.notes.push_back(outlet_label(w, d) + ": the hopper widened from " + text(base.hopper->width) + " m to " +
                               text(g.width) + " m (" + text(kStudySizeFactor) + " D0)");
      if (g.grains_added)
        report.notes.push_back(outlet_label(w, d) + ": " + std::to_string(g.grains) + " grains (the scene has " +
                               std::to_string(base.hopper->grain_count) + ") for a bed " + text(kStudySizeFactor) +
                               " D0 deep");
      for (std::uint64_t seed : report.seeds) p.scenes.push_back(outlet_scene(base, g, seed));
    }
    for (const std::string& w : p.ls.warnings) {
      if (root) std::fprintf(stderr, "warning: %s\n", w.c_str());
      report.notes.push_back("warning: " + w);
    }
    ensure_directory(p.out);
    return p;
  };
  Plan plan;
  try {
    plan = make_plan();
  } catch (...) {
    if (!root) std::freopen("/dev/null", "w", stderr);  // rank 0 says it
    throw;
  }
  // One study per folder (the lock), and no other command's or study's files beside its own. Rank 0
  // holds the lock; the others learn whether it could.
  std::optional<FolderLock> lock;
  std::string refused;
  if (root) {
    try {
      lock.emplace(plan.out);
      prepare_output_folder(plan.out, "study", a.overwrite, resume.has_value());
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (ranks.broadcast(refused.empty() ? 0 : 1)) {
    if (!root) std::freopen("/dev/null", "w", stderr);  // rank 0 says it
    throw std::runtime_error(root ? refused : "rank 0 refused the output folder");
  }
  const Scene& base = plan.ls.scene;
  const double d = base.hopper->sizes.largest();
  StudyReport& report = plan.report;

  // This rank's share: contiguous replicas, balanced by grain count (every replica runs the same steps).
  std::vector<std::int64_t> weights;
  std::size_t grains = 0;
  for (const Scene& s : plan.scenes) weights.push_back(static_cast<std::int64_t>(s.grains.size()));
  for (std::int64_t w : weights) grains += static_cast<std::size_t>(w);
  const std::vector<std::size_t> split = split_by_weight(weights, ranks.size());
  BackendOptions opt;
  // Threads: the cores this rank may use (OpenMP counts the ones mpirun bound it to), shared with the
  // other ranks on its host.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.threads = a.threads > 0 ? a.threads : std::max(1, std::min(omp_get_max_threads(), cores / ranks.local_size()));
  opt.tune_threads = a.threads <= 0;  // none given: follow the machine's load (thread_tuner.h)
  opt.precision = a.precision;
  if (ranks.size() > 1) opt.cuda_device = ranks.local_rank();  // one GPU per rank, round robin on the host
  auto announce = [&](const std::string& backend) {
    if (!root) return;
    std::printf("study        %zu outlets × %d seeds = %zu replicas, %zu grains, %.4g s each; backend %s, %d threads",
                plan.widths.size(), a.seeds, plan.scenes.size(), grains, base.end_time, backend.c_str(), opt.threads);
    if (ranks.size() > 1) std::printf(" per rank, %d MPI ranks", ranks.size());
    std::printf("\noutput       %s/\n", plan.out.c_str());
    std::fflush(stdout);
  };

  // One process: checkpoints, and a signal stops the study with one (over MPI ranks, neither).
  std::optional<CommandCheckpoints> checkpoints;
  if (ranks.size() == 1)
    checkpoints.emplace(plan.out, scene_source, scene_text, command_cadence(base.checkpoint_every, a.checkpoint_every),
                        resume ? resume->checkpoint.recipe.wall_seconds : 0.0);
  ShareRun run{
      a, opt, plan.out, d, plan.ls.warnings, root, resume ? &*resume : nullptr, checkpoints ? &*checkpoints : nullptr};

  std::vector<ReplicaResult> results;
  std::string backend_name;
  double work = 0;  // particle-steps, over every rank's replicas
  // Rank 0: the study from every replica's results.
  auto finish = [&]() -> int {
    const double wall = checkpoints ? checkpoints->wall_seconds()
                                    : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::vector<RunSummary> summaries;
    for (const ReplicaResult& r : results) summaries.push_back(r.summary);
    write_file_atomically(plan.out + "/replicas.csv", replicas_csv(summaries));

    // Per outlet: its seeds' replicas are consecutive.
    for (std::size_t o = 0; o < plan.widths.size(); ++o) {
      std::vector<SeedRun> runs;
      const std::size_t r0 = o * static_cast<std::size_t>(a.seeds);
      for (std::size_t r = r0; r < r0 + static_cast<std::size_t>(a.seeds); ++r)
        runs.push_back({&results[r].summary, results[r].fields.get(), results[r].grains_in_hopper});
      report.outlets.push_back(summarize_outlet(plan.geometry[o], plan.scenes[r0], runs, plan.heights));
    }
    for (const OutletStudy& o : report.outlets)
      if (o.bed_depth.n && o.bed_depth.mean < kStudySizeFactor * o.geometry.outlet_width)
        report.notes.push_back(outlet_label(o.geometry.outlet_width, d) + ": the settled bed measured " +
                               text(o.bed_depth.mean) + " m deep, less than " + text(kStudySizeFactor) +
                               " D0 = " + text(kStudySizeFactor * o.geometry.outlet_width) +
                               " m (the estimate assumes a solid fraction of " + text(kNominalPacking) + ")");
    const HopperSpec& h = *base.hopper;
    report.fits = fit_study(report.outlets, base.silo, h.thickness);
    report.scene = base.name;
    report.scene_file = base.source_path;
    report.backend = backend_name.empty() ? summaries.front().backend : backend_name;
    report.threads = opt.threads;
    report.ranks = ranks.size();
    report.three_d = base.silo;
    report.diameter = d;
    report.thickness = h.thickness;
    report.end_time = base.end_time;
    report.settle_time = h.settle_time;
    report.steady_after = base.steady_after;
    report.profile_heights = plan.heights;
    report.wall_seconds = wall;
    report.steps = summaries.front().steps;
    report.particle_steps_per_second = work / wall;
    report.grains = static_cast<std::int64_t>(grains);
    write_study_files(plan.out, report);
    return print_study(report, d, plan.out) ? kExitUnstable : 0;
  };

  // From here on a failure is this rank's alone: end the job (the others would wait for its results).
  try {
    const std::vector<Scene> share(plan.scenes.begin() + split[ranks.rank()],
                                   plan.scenes.begin() + split[ranks.rank() + 1]);
    std::vector<ReplicaResult> mine;
    if (share.empty()) announce(a.backend);
    else if (const int signal = run_share(run, share, split[ranks.rank()], plan.scenes.size(), announce, mine,
                                          backend_name, work))
      return exit_code_for_signal(signal);  // one process: the checkpoint and the replicas' files are written
    if (ranks.size() == 1) results = std::move(mine);
    // Each rank's results and its particle-steps, to rank 0.
    const std::vector<std::string> packed =
        ranks.size() == 1
            ? std::vector<std::string>{}
            : ranks.gather(pack_replica_results(mine) + std::string(reinterpret_cast<const char*>(&work), sizeof work));
    for (int k = 0; root && ranks.size() > 1 && k < ranks.size(); ++k) {
      const std::string& bytes = packed[k];
      if (bytes.size() < sizeof work) throw std::runtime_error("study: rank " + std::to_string(k) + " sent nothing");
      double rank_work = 0;
      std::memcpy(&rank_work, bytes.data() + bytes.size() - sizeof work, sizeof work);
      if (k > 0) work += rank_work;
      const std::vector<Scene> theirs(plan.scenes.begin() + split[k], plan.scenes.begin() + split[k + 1]);
      for (ReplicaResult& r : unpack_replica_results(bytes.substr(0, bytes.size() - sizeof work), theirs))
        results.push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    if (ranks.size() > 1) ranks.abort(e.what(), 1);
    throw;
  }
  if (!root) return ranks.broadcast(0);
  int code = 0;
  try {
    code = finish();
  } catch (const std::exception& e) {
    if (ranks.size() > 1) ranks.abort(e.what(), 1);
    throw;
  }
  return ranks.broadcast(code);
}

}  // namespace sg::app
