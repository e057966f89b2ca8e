#include "apps/sandglass/commands.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/sandglass/cli_checks.h"
#include "apps/sandglass/frame_flags.h"
#include "apps/sandglass/interrupts.h"
#include "apps/sandglass/output_folder.h"
#include "apps/sandglass/progress.h"
#include "apps/sandglass/replica_run.h"
#include "apps/sandglass/run_checkpoints.h"
#ifdef SANDGLASS_WITH_MOVIE
#include "apps/sandglass/movie_flags.h"
#include "render/movie/movie_encoder.h"
#endif
#include "core/backend/backend_choice.h"
#include "core/io/folder_lock.h"
#include "core/io/output_writes.h"
#include "core/io/text.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/replicas.h"
#include "core/scene/run_limits.h"
#include "core/scene/scene_loader.h"
#include "core/scene/scene_template.h"
#include "core/sim/health_monitor.h"
#include "core/sim/instability_output.h"
#include "core/sim/run_checks.h"
#include "core/sim/run_output.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"
#include "render/image.h"

namespace sg::app {

namespace {

LoadedScene load(const std::string& path) {
  LoadedScene s = path.empty() ? load_scene_string(embedded_default_scene(), "<embedded hopper_default.toml>")
                               : load_scene_file(path);
  for (const auto& w : s.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return s;
}

// A run stopped by a failed stability check: keep what it has, say where, exit kExitUnstable.
int report_instability(const std::string& out, Simulation& sim, const RunOutput& output, const InstabilityError& e) {
  output.write_timeseries();
  const std::string csv = write_instability(out, sim, e);
  std::fprintf(stderr, "error: unstable run stopped at %s\n", e.what());
  std::fprintf(stderr, "       last good state (step %llu, t = %.9g s) written to %s; details in %s/instability.json\n",
               static_cast<unsigned long long>(e.last_good_step()), e.last_good_time(), csv.c_str(), out.c_str());
  return kExitUnstable;
}

// The run in slices ending at each frame time, a frame drawn after each; progress is reported against
// the whole run.
void run_with_frames(const RunArgs& a, Simulation& sim, const std::function<void(const Progress&)>& progress,
                     const std::function<double()>& at_slice_end) {
  const render::ViewOptions fitted = view_options(a.view, render::scene_geometry(sim.scene()));
  const int width = fitted.width, height = fitted.height;
  // A movie without --every shows simulated time in real time: one frame every 1/fps s.
  const double every = a.every > 0 ? a.every : 1.0 / a.fps;
  std::vector<render::FrameSink*> sinks;
  double encoder_set_up_s = 0;
  std::unique_ptr<render::PngFrameSink> png;
  if (!a.frames.empty()) sinks.push_back((png = std::make_unique<render::PngFrameSink>(a.frames, width, height)).get());
#ifdef SANDGLASS_WITH_MOVIE
  std::unique_ptr<render::MovieEncoder> movie;
  if (!a.movie.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    render::MovieSettings ms;
    ms.path = a.movie, ms.width = width, ms.height = height, ms.fps = a.fps;
    sinks.push_back((movie = std::make_unique<render::MovieEncoder>(ms)).get());
    encoder_set_up_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
#endif  // (a build without the encoder refused --movie before the run: frame_flags.h)
  FrameRecorder recorder(a.view, every, sim, sinks);
  if (png) std::printf("frames       every %.4g s into %s/frame_NNNNNN.png\n", every, a.frames.c_str());
  if (!a.movie.empty())
    std::printf("movie        %s, %d frames/s, one frame every %.4g simulated s\n", a.movie.c_str(), a.fps, every);
  std::printf("renderer     %s\n", recorder.description().c_str());
  std::fflush(stdout);
  const double end = sim.scene().end_time;
  const auto start = std::chrono::steady_clock::now();
  const auto report = [&](const Progress& p) {
    Progress whole = p;
    whole.end_time = end;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    whole.eta_seconds = p.time > 0 ? elapsed * (end - p.time) / p.time : 0.0;
    progress(whole);
  };
  recorder.capture_due();  // t = 0
  while (recorder.next_time() <= end + 0.5 * sim.scene().dt && !sim.stop_requested()) {
    sim.run(recorder.next_time(), report, 0.5, at_slice_end);
    if (!sim.stop_requested()) recorder.capture_due();
  }
  if (double(sim.steps()) * sim.scene().dt < end - 0.5 * sim.scene().dt && !sim.stop_requested())
    sim.run(end, report, 0.5, at_slice_end);
  recorder.finish();  // the frames still in the pixel buffers
  for (render::FrameSink* sink : sinks) sink->finish();
  if (png) std::printf("frames       %d written to %s\n", recorder.frames(), a.frames.c_str());
  const FrameRecorder::Times t = recorder.times();
  const double per = 1e3 / std::max(recorder.frames(), 1);
  std::printf("renderer     %d frames, %.2f ms each on the run's thread (fill %.2f, describe %.2f, draw calls %.2f, "
              "readback %.2f "
              "of which waiting %.2f); set-up %.2f s (movie encoder %.2f s)\n",
              recorder.frames(), per * t.per_frame_s(), per * t.fill_s, per * t.describe_s, per * t.draw_s,
              per * t.readback_s, per * t.waiting_s, t.set_up_s + encoder_set_up_s, encoder_set_up_s);
#ifdef SANDGLASS_WITH_MOVIE
  if (movie) {
    const auto st = movie->stats();
    std::printf(
        "movie        %lld frames written to %s (the run waited %.2f s for the encoder, %.2f s copying frames)\n",
        static_cast<long long>(st.frames_pushed), a.movie.c_str(), st.blocked_s, st.copy_s);
  }
#endif
}

// SIGINT/SIGTERM: the checkpoint of the state now, then every output up to now (summary.json says
// "interrupted"); exits 128 + the signal.
int finish_interrupted(const RunStart& rs, Simulation& sim, RunOutput& output, RunCheckpoints& checkpoints, int signal,
                       const BackendOptions& opt) {
  checkpoints.write(true);
  const double now = static_cast<double>(sim.steps()) * sim.scene().dt;
  try {
    sim.finish();
  } catch (const InstabilityError& e) {
    return report_instability(rs.out, sim, output, e);
  }
  RunSummary summary = summarize_run(sim, checkpoints.wall_seconds(), opt.threads, rs.loaded.warnings);
  summary.run_id = rs.run_id;
  summary.interrupted = true;
  if (rs.resume) summary.resumed_from = rs.checkpoint->recipe.time;
  output.write_final(summary);
  std::fprintf(stderr,
               "interrupted  at t = %.6g s of %.6g (step %llu): checkpoint %s; the outputs up to then are in %s\n"
               "             continue with: sandglass run --resume %s\n",
               now, sim.scene().end_time, static_cast<unsigned long long>(sim.steps()), checkpoints.path().c_str(),
               rs.out.c_str(), rs.out.c_str());
  return exit_code_for_signal(signal);
}

}  // namespace

void print_scene_header(const Scene& s, const TimeStepReport& ts) {
  std::printf("scene        %s (%s)\n", printable(s.name).c_str(), printable(s.source_path).c_str());
  std::printf("grains       %zu, walls %zu, materials %zu\n", s.grains.size(), s.walls.size(), s.materials.size());
  std::printf("Rayleigh     T_R = %.4g s\n", ts.rayleigh_time);
  const bool hertz = std::isfinite(ts.contact_time) && ts.contact_time > 0 && ts.dt_over_contact > 0;
  if (hertz)
    std::printf("Hertz        t_c = %.4g s at %.3g m/s (%s)\n", ts.contact_time, ts.impact_speed,
                ts.impact_speed_source.c_str());
  else
    std::printf("Hertz        no contact time: the impact speed is %.3g m/s (%s); give time.expected_impact_speed\n",
                ts.impact_speed, ts.impact_speed_source.c_str());
  if (hertz)
    std::printf("time step    dt = %.4g s = %.3f T_R = t_c/%.1f\n", ts.dt, ts.dt_over_rayleigh,
                1.0 / ts.dt_over_contact);
  else std::printf("time step    dt = %.4g s = %.3f T_R\n", ts.dt, ts.dt_over_rayleigh);
  if (std::isfinite(ts.stable_dt))
    std::printf("damping      dt below %.4g s (= %.3f T_R) for the explicit step with the contacts' damping "
                "(%s, damping ratio %.3g)\n",
                ts.stable_dt, ts.stable_dt / ts.rayleigh_time, printable(ts.stable_dt_pair).c_str(),
                ts.stable_damping_ratio);
  std::printf("run          %.4g s simulated, %.0f steps\n", s.end_time, s.end_time / ts.dt);
}

void print_flow(const RunSummary& r) {
  if (r.flow_rate.valid)
    std::printf("flow rate    %.5g ± %.2g kg/s over [%.3f, %.3f] s (%s)\n", r.flow_rate.rate, r.flow_rate.uncertainty,
                r.flow_rate.window_start, r.flow_rate.window_end, r.flow_rate.note.c_str());
  else std::printf("flow rate    not measured: %s\n", r.flow_rate.note.c_str());
  if (r.steady.found)
    std::printf("steady from  %.3f s: %.5g ± %.2g kg/s over [%.3f, %.3f] s (detected; summary.json steady_state)\n",
                r.steady.start, r.steady.rate.rate, r.steady.rate.uncertainty, r.steady.start,
                r.steady.rate.window_end);
  for (const auto& w : r.warnings)
    if (w.rfind("steady state:", 0) == 0) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

void add_check_options(CLI::App& cmd, CheckArgs& a) {
  cmd.add_option("scene", a.scene, "Scene file (TOML); omit for the embedded default scene")->check(CLI::ExistingFile);
}

int check_command(const CheckArgs& a) {
  const LoadedScene ls = load(a.scene);
  const Scene& sc = ls.scene;
  print_scene_header(sc, compute_time_step(sc));
  if (sc.hopper) {
    const HopperSpec& h = *sc.hopper;
    std::printf("hopper       L = %.4g m, W = %.4g m, H = %.4g m, D0 = %.4g m (%.2f d), outlet opens at %.3g s, %s\n",
                h.width, h.thickness, h.height, h.outlet_width, h.outlet_width / h.sizes.largest(), h.settle_time,
                h.discharge == HopperSpec::Discharge::Recycle ? "recycling" : "deleting discharged grains");
  }
  std::printf("neighbours   skin %.3g d, rebuilt once a grain moved %.3g of it%s\n", sc.neighbor_skin,
              sc.rebuild_trigger, sc.rebuild_trigger > 0.5 ? " (above 0.5: contacts can be missed)" : "");
  std::fflush(stdout);
  // Every check the run makes, for every replica (core/sim/run_checks.h); throws SceneError (exit 2).
  const CheckedRun run = check_run(sc);
  if (sc.replicas.count > 0) std::printf("replicas     %d, %.0f grains in all\n", sc.replicas.count, run.grains);
  std::printf("memory       ≈ %.1f MiB (CPU backend%s)\n", run.memory_bytes / (1024.0 * 1024.0),
              sc.replicas.count > 0 ? ", every replica" : "");
  std::printf("outputs      ≈ %.1f MiB written (with snapshots; docs/scenes.md#limits)\n",
              run.output_bytes / (1024.0 * 1024.0));
  std::printf("ok: %s is valid\n", printable(sc.source_path).c_str());
  return 0;
}

void add_default_scene_options(CLI::App& cmd, DefaultSceneArgs& args) {
  cmd.add_flag("--all", args.all,
               "Every key of a scene file, each with its unit, default and allowed values: the default scene "
               "with the other keys at their defaults (docs/scenes.md)");
}

int default_scene_command(const DefaultSceneArgs& args) {
  std::fputs(args.all ? scene_template().c_str() : embedded_default_scene(), stdout);
  return 0;
}

void add_run_options(CLI::App& cmd, RunArgs& run) {
  cmd.add_option("scene", run.scene, "Scene file (TOML); omit for the embedded default scene")
      ->check(CLI::ExistingFile);
  cmd.add_option("--backend", run.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--out", run.out, "Output folder (default sandglass-output/<scene name>)");
  cmd.add_option("--time", run.time, "Simulated time to run, s (overrides time.end_time)")->check(kPositive);
  cmd.add_option("--seed", run.seed,
                 "Random seed (overrides the scene's seed): the hopper is filled again with it and it "
                 "places recycled grains; hopper and silo scenes only")
      ->check(CLI::Validator([](std::string& t) { return is_seed_text(t) ? std::string() : std::string(kSeedRule); },
                             "SEED"));
  cmd.add_option("--replicas", run.replicas,
                 "Run N independent replicas of the scene at once (seeds seed, seed + 1, ...; the scene's "
                 "[replicas] lists may set seeds, outlet widths and grain counts); outputs in DIR/replica_NNN/")
      ->check(CLI::Range(1, 65536));
  cmd.add_option("--threads", run.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_flag("--overwrite", run.overwrite,
               "Clear the outputs of an earlier run in the output folder first (without it they are refused)");
  cmd.add_option("--resume", run.resume,
                 "Continue the run in this output folder from its last checkpoint (checkpoint.sgc), to its end "
                 "time; its outputs equal those of the run uninterrupted");
  cmd.add_option("--from", run.from,
                 "Start a new run from the state of a checkpoint (a file, or a run's folder), e.g. a settled "
                 "fill; change it with --outlet, --seed (the recycling's draws), --time");
  cmd.add_option("--outlet", run.outlet, "With --from: the outlet width, in grain diameters (6d) or metres");
  cmd.add_option("--checkpoint-every", run.checkpoint_every,
                 "Override output.checkpoint_every: simulated seconds (0.5), a wall-clock time (\"5 min\", "
                 "\"90 s\") or off");
  cmd.add_flag("!--no-snapshots", run.snapshots, "Do not write VTK snapshots");
  cmd.add_option("--precision", run.precision, "CUDA backend: float (default) or double; the CPU is double")
      ->check(CLI::IsMember({"float", "double"}));
  CLI::Option* frames = cmd.add_option("--frames", run.frames, "Write PNG frames into this folder (needs --every)");
  cmd.add_option("--every", run.every, "Simulated seconds between frames (with --movie, default 1/fps: real time)")
      ->check(kPositive);
  frames->needs(cmd.get_option("--every"));
  CLI::Option* movie = cmd.add_option("--movie", run.movie, "Write an H.264 MP4 movie of the run");
  CLI::Option* fps = cmd.add_option("--fps", run.fps, "Movie frames per second (default 30)")->needs(movie);
#ifdef SANDGLASS_WITH_MOVIE
  movie->check(movie_path_check());
  fps->check(fps_check());
#else
  (void)fps;
#endif
  add_render_options(&cmd, run.view, true);
  add_readback_option(&cmd, run.view);
  // The picture flags draw frames: without --frames or --movie they would be ignored, so refuse them.
  cmd.parse_complete_callback([&cmd]() {
    if (cmd.count("--frames") || cmd.count("--movie")) return;
    for (const char* f :
         {"--every", "--size", "--colour-map", "--speed-range", "--gl", "--camera", "--samples", "--no-hud",
          "--no-colour-bar", "--region", "--inset", "--dim-recycled", "--heat-map", "--readback-buffers"})
      if (cmd.count(f))
        throw CLI::ValidationError(f, "sets how frames are drawn: give --frames DIR (with --every) or --movie "
                                      "FILE.mp4 too, or leave it out");
  });
}

int run_command(const RunArgs& given) {
  RunStart rs = prepare_run(given);
  if (rs.complete) {
    std::printf("complete     %s holds its run, finished at t = %.6g s (summary.json): nothing to resume\n",
                rs.out.c_str(), rs.complete_time);
    return 0;
  }
  const RunArgs& a = rs.args;
  Scene& scene = rs.loaded.scene;
  const std::string& out = rs.out;
  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  opt.tune_threads = a.threads <= 0;  // none given: follow the machine's load (thread_tuner.h)
  opt.precision = a.precision;
  // The flags the backend or the renderer would refuse, before the lock and the first output.
  check_backend_choice(a.backend, opt);
  refuse_bad_frame_flags(a, scene, out);
  const FolderLock lock(out);  // also the check that the folder can be written, before any step
  prepare_output_folder(out, "run", a.overwrite, rs.resume);
  if (scene.replicas.count > 0) return run_replicas(rs, opt);
  Simulation sim(scene, a.backend, opt);
  print_scene_header(sim.scene(), sim.time_step());
  std::printf("backend      %s, %d threads%s\noutput       %s\n", sim.backend().name().c_str(), opt.threads,
              sim.thread_tuner() ? " (fewer while other processes hold cores)" : "", out.c_str());

  if (!rs.resume) start_from_checkpoint(rs, sim, {});  // --from: before the first snapshot
  // The snapshots record the frames' colour range where one was given, so that render draws them alike.
  RunOutput output(out, sim, a.snapshots, 0, rs.resume, frame_speed_range(a.view));
  if (rs.resume) start_from_checkpoint(rs, sim, {&output});
  RunCheckpoints checkpoints(rs, sim, {&output});
  const std::uint64_t first_step = sim.steps();  // a resumed or continued run starts past 0
  print_start(rs, sim, checkpoints);
  std::fflush(stdout);
  const InterruptGuard interrupts;
  sim.watch_stop_flag(interrupts.flag());
  ProgressPrinter printer(stderr_is_terminal());
  const auto report = [&printer, &checkpoints](const Progress& p) {
    printer(p);
    checkpoints.poll();
  };
  const auto at_slice_end = [&checkpoints] { return checkpoints.at_slice_end(); };
  try {
    if (a.frames.empty() && a.movie.empty()) sim.run(scene.end_time, report, 0.5, at_slice_end);
    else run_with_frames(a, sim, report, at_slice_end);
  } catch (const InstabilityError& e) {
    printer.finish();
    return report_instability(out, sim, output, e);
  }
  printer.finish();
  if (interrupts.signal()) return finish_interrupted(rs, sim, output, checkpoints, interrupts.signal(), opt);
  checkpoints.write_final();

  RunSummary summary = summarize_run(sim, checkpoints.wall_seconds(), opt.threads, rs.loaded.warnings);
  summary.run_id = rs.run_id;
  if (rs.resume) summary.resumed_from = rs.checkpoint->recipe.time;
  try {
    output.write_final(summary);
  } catch (const OutputError& e) {
    for (const std::string& f : e.failures()) std::fprintf(stderr, "error: not written: %s\n", f.c_str());
    if (checkpoints.last_written_time() == summary.simulated_time)
      std::fprintf(stderr,
                   "       the run's end state is in %s: make room and `sandglass run --resume %s` writes "
                   "them again\n",
                   checkpoints.path().c_str(), out.c_str());
    return 1;
  }
  std::printf("done         %s in %.2f s wall (%.3g particle-steps/s), %llu neighbour rebuilds\n",
              steps_run(first_step, summary.steps).c_str(), summary.wall_seconds, summary.particle_steps_per_second,
              static_cast<unsigned long long>(summary.neighbor_rebuilds));
  if (checkpoints.written() > 0)
    std::printf("checkpoint   %d written to %s, the last at t = %.6g s\n", checkpoints.written(),
                checkpoints.path().c_str(), checkpoints.last_written_time());
  std::printf("discharged   %lld grains, %.5g kg\n", static_cast<long long>(summary.discharged_grains),
              summary.discharged_mass);
  print_flow(summary);
  if (summary.threads_final > 0)
    std::printf("threads      %d at the end (%d probe slices, %d changes of the count)\n", summary.threads_final,
                summary.thread_probes, summary.thread_changes);
  if (sim.health().enabled())
    std::printf("stability    %llu checks, healthy; %.3g s in checks = %.2f %% of the step time\n",
                static_cast<unsigned long long>(sim.health().checks()), sim.health_seconds(),
                100.0 * sim.health_seconds() / std::max(1e-12, sim.step_seconds()));
  std::printf("wrote        %s/{summary.json, timeseries.csv, particles_final.csv%s%s}\n", out.c_str(),
              sim.fields() && sim.fields()->snapshots() ? ", fields.csv, arch.csv, centerline.csv" : "",
              a.snapshots && scene.snapshot_every > 0 ? ", snapshots.pvd, snapshots/*.vtu" : "");
  return 0;
}

}  // namespace sg::app
