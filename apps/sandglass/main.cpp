// sandglass: command-line entry point. `sandglass --help` lists the sub-commands.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>

#include "apps/sandglass/accuracy_command.h"
#include "apps/sandglass/bench_command.h"
#include "apps/sandglass/commands.h"
#include "apps/sandglass/gui_command.h"
#ifdef SANDGLASS_WITH_MOVIE
#include "apps/sandglass/movie_flags.h"
#endif
#include "apps/sandglass/render_command.h"
#include "apps/sandglass/sweep_command.h"
#include "apps/sandglass/validate.h"
#include "core/scene/toml_reader.h"
#include "core/sim/instability_output.h"
#include "core/version.h"

namespace {
// A number > 0. CLI11's PositiveNumber reports "not in range 0.000000 to 1.797…e+308"; this names the rule.
const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v)) return "must be a number > 0, got '" + text + "'";
      if (!(v > 0) || !std::isfinite(v)) return "must be a finite number > 0, got " + text;
      return {};
    },
    "> 0");
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sandglass: DEM of granular discharge from hoppers and silos"};
  app.set_version_flag("--version", std::string("sandglass ") + sg::sandglass_version());
  app.require_subcommand(1);

  sg::app::RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scene (the embedded default hopper if none is given)");
  run_cmd->add_option("scene", run.scene, "Scene file (TOML); omit for the embedded default scene")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--backend", run.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  run_cmd->add_option("--out", run.out, "Output folder (default sandglass-output/<scene name>)");
  run_cmd->add_option("--time", run.time, "Simulated time to run, s (overrides time.end_time)")
      ->check(kPositive);
  run_cmd->add_option("--seed", run.seed,
                      "Random seed (overrides the scene's seed): the hopper is filled again with it and it "
                      "places recycled grains; hopper and silo scenes only");
  run_cmd->add_option("--threads", run.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  run_cmd->add_flag("!--no-snapshots", run.snapshots, "Do not write VTK snapshots");
  run_cmd->add_option("--precision", run.precision, "CUDA backend: float (default) or double; the CPU is double")
      ->check(CLI::IsMember({"float", "double"}));
  CLI::Option* frames_opt = run_cmd->add_option("--frames", run.frames, "Write PNG frames into this folder (needs --every)");
  run_cmd->add_option("--every", run.every, "Simulated seconds between frames (with --movie, default 1/fps: real time)")
      ->check(kPositive);
  frames_opt->needs(run_cmd->get_option("--every"));
  CLI::Option* movie_opt = run_cmd->add_option("--movie", run.movie, "Write an H.264 MP4 movie of the run");
  CLI::Option* fps_opt = run_cmd->add_option("--fps", run.fps, "Movie frames per second (default 30)")->needs(movie_opt);
#ifdef SANDGLASS_WITH_MOVIE
  movie_opt->check(sg::app::movie_path_check());
  fps_opt->check(sg::app::fps_check());
#else
  (void)fps_opt;
#endif
  sg::app::add_render_options(run_cmd, run.view, true);
  sg::app::add_readback_option(run_cmd, run.view);

  sg::app::RenderCommandArgs render_args;
  CLI::App* render_cmd = app.add_subcommand("render", "Render a saved snapshot (.vtu) to a PNG");
  render_cmd->add_option("snapshot", render_args.snapshot, "Snapshot written by sandglass run")->required()->check(CLI::ExistingFile);
  render_cmd->add_option("-o,--output", render_args.output, "PNG to write")->required();
  render_cmd->add_option("--scene", render_args.scene, "Scene file for the walls and framing (default: none, frame the grains)")
      ->check(CLI::ExistingFile);
  sg::app::add_render_options(render_cmd, render_args.view, false);

  sg::app::BenchRenderArgs bench_render;
  CLI::App* bench_render_cmd = app.add_subcommand("bench-render", "Frames per second of draw + readback for N synthetic grains");
  bench_render_cmd->add_option("--grains", bench_render.grains, "Grains (default 100000)")->check(CLI::Range(1L, 100000000L));
  bench_render_cmd->add_option("--frames", bench_render.frames, "Frames timed (default 30)")->check(CLI::Range(1, 100000));
  bench_render_cmd->add_option("--backend", bench_render.backend, "cpu (host upload, default) or cuda (CUDA–GL interop)")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  sg::app::add_render_options(bench_render_cmd, bench_render.view, false);
  sg::app::add_readback_option(bench_render_cmd, bench_render.view);
  bench_render_cmd->add_flag("!--no-gpu-timing", bench_render.gpu_timing, "Do not time the GPU phases (GL timestamp queries)");

  std::string check_scene;
  CLI::App* check_cmd = app.add_subcommand("check", "Validate a scene and print its derived quantities");
  check_cmd->add_option("scene", check_scene, "Scene file (TOML); omit for the embedded default scene")
      ->check(CLI::ExistingFile);

  CLI::App* default_cmd = app.add_subcommand("default-scene", "Print the embedded default scene (a starting point)");

  sg::app::ValidateArgs validate;
  CLI::App* validate_cmd =
      app.add_subcommand("validate", "Run the Chung & Ooi (2011) impact benchmarks against their analytical values");
  validate_cmd->add_option("--backend", validate.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  validate_cmd->add_option("--out", validate.out, "Output folder (default sandglass-output/validation)");
  validate_cmd->add_option("--precision", validate.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));

  sg::app::BenchArgs bench;
  CLI::App* bench_cmd = app.add_subcommand("bench", "Time the standard benchmark scenes, one row each");
  bench_cmd->add_option("--backend", bench.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  bench_cmd->add_option("--precision", bench.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  bench_cmd->add_option("--json", bench.json, "Also write the rows as JSON to this file");
  bench_cmd->add_option("--threads", bench.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  bench_cmd->add_option("--scale", bench.scale,
                        "Multiply the steps of each case (default 1 on a GPU, 0.01 on the CPU)")
      ->check(kPositive);
  bench_cmd->add_option("--only", bench.only, "Run only the cases whose name contains this text");
  bench_cmd->add_flag("--specialisations", bench.specialisations,
                      "Time the specialised loops (frictionless, rotation off, 2D) against the general loop instead");

  sg::app::SweepArgs sweep;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "One run per outlet width, then the Beverloo fit");
  sweep_cmd->add_option("scene", sweep.scene, "Hopper or silo scene (TOML); omit for the embedded default")
      ->check(CLI::ExistingFile);
  sweep_cmd->add_option("--outlet", sweep.outlets, "Outlet widths: 4d,6d,8d (grain diameters) or metres")->required();
  sweep_cmd->add_option("--backend", sweep.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  sweep_cmd->add_option("--precision", sweep.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  sweep_cmd->add_option("--out", sweep.out, "Output folder (default sandglass-output/<scene>-sweep)");
  sweep_cmd->add_option("--threads", sweep.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  sweep_cmd->add_option("--time", sweep.time, "Simulated time of each run, s (default: the scene's)")
      ->check(kPositive);

  sg::app::GuiArgs gui;
  CLI::App* gui_cmd = sg::app::add_gui_command(app, gui);

  sg::app::AccuracyArgs accuracy;
  CLI::App* accuracy_cmd = app.add_subcommand(
      "accuracy", "Run time against error: sweep dt / T_R, precision and skin on the impact benchmarks and a hopper");
  accuracy_cmd->add_option("--backend", accuracy.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  accuracy_cmd->add_option("--precision", accuracy.precisions,
                           "Comma list of float, double (default: double on the CPU, float,double on CUDA)");
  accuracy_cmd->add_option("--dt", accuracy.dt_fractions, "Comma list of dt / T_R (default 0.02,0.05,0.1,0.2,0.3,0.5)");
  accuracy_cmd->add_option("--skin", accuracy.skins, "Hopper neighbour skins, largest diameters (default 0.15,0.3,0.6)");
  accuracy_cmd->add_option("--rebuild", accuracy.rebuild_triggers,
                           "Comma list of hopper rebuild triggers: the fraction of the skin a grain may move before "
                           "the list is rebuilt (default 0.5, which misses no contact; up to 1)");
  accuracy_cmd->add_option("--reference-dt", accuracy.reference_dt, "dt / T_R of the hopper reference run (default 0.02, double)")
      ->check(CLI::Range(1e-4, 1.0));
  accuracy_cmd->add_option("--reference-skin", accuracy.reference_skin, "Skin of the reference run (default 0.3)")
      ->check(CLI::Range(1e-3, 2.0));
  accuracy_cmd->add_option("--reference-seeds", accuracy.reference_seeds,
                           "Reference runs with seeds seed, seed+1, ... (default 1): their mean is the reference, "
                           "their spread the scatter of one run")
      ->check(CLI::Range(1, 100));
  accuracy_cmd->add_option("--reference-from", accuracy.reference_from,
                           "reference.json of an earlier sweep of the same scene, grains, times and seed: compare "
                           "against it instead of running the reference again")
      ->check(CLI::ExistingFile)
      ->excludes("--reference-dt")
      ->excludes("--reference-skin")
      ->excludes("--reference-seeds");
  accuracy_cmd->add_option("--cases", accuracy.cases, "Comma list of impact, hopper (default both)");
  accuracy_cmd->add_option("--scene", accuracy.scene, "Hopper or silo scene (default: the embedded default hopper)")
      ->check(CLI::ExistingFile);
  accuracy_cmd->add_option("--grains", accuracy.grains, "Grains poured into the hopper (default: the scene's)")
      ->check(CLI::Range(10, 200000000));
  accuracy_cmd->add_option("--hopper-time", accuracy.hopper_time, "Simulated time of each hopper run, s (default: the scene's)")
      ->check(kPositive);
  accuracy_cmd->add_option("--settle-time", accuracy.settle_time, "s with the outlet closed (default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  accuracy_cmd->add_option("--threads", accuracy.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  accuracy_cmd->add_option("--out", accuracy.out, "Output folder (default sandglass-output/accuracy)");
  accuracy_cmd->add_flag("!--no-plot", accuracy.plot, "Do not run the plot script (it is still written)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run_cmd) return sg::app::run_command(run);
    if (*check_cmd) return sg::app::check_command(check_scene);
    if (*default_cmd) return sg::app::print_default_scene();
    if (*validate_cmd) return sg::app::validate_command(validate);
    if (*bench_cmd) return sg::app::bench_command(bench);
    if (*sweep_cmd) return sg::app::sweep_command(sweep);
    if (*accuracy_cmd) return sg::app::accuracy_command(accuracy);
    if (*render_cmd) return sg::app::render_command(render_args);
    if (*bench_render_cmd) return sg::app::bench_render_command(bench_render);
    if (*gui_cmd) return sg::app::gui_command(gui);
  } catch (const sg::SceneError& e) {
    for (const auto& line : e.errors()) std::fprintf(stderr, "error: %s\n", line.c_str());
    return 2;
  } catch (const sg::InstabilityError& e) {
    std::fprintf(stderr, "error: unstable run stopped at %s\n", e.what());
    return sg::kExitUnstable;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
