#include "apps/sandglass/study_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "apps/sandglass/cli_checks.h"
#include "apps/sandglass/progress.h"
#include "core/io/atomic_file.h"
#include "core/io/text.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "core/sim/instability_output.h"
#include "core/sim/replica_output.h"
#include "core/sim/run_output.h"
#include "core/study/study_output.h"

namespace sg::app {

namespace {

constexpr int kMaxReplicas = 65536;  // as [replicas] allows
// The steady-state detector compares a first 0.1 s block with at least 4 later ones.
constexpr double kShortestSteadyDischarge = 0.5;  // s

std::string text(double v) { return printf_string("%.4g", v); }

// "0,0.25,0.5,1" → heights in units of D0, each in [0, 10].
std::vector<double> parse_heights(const std::string& list) {
  std::vector<double> out;
  for (const std::string& item : split_list(list)) {
    double v = 0;
    if (!finite_number(item, v) || !(v >= 0 && v <= 10))
      throw std::runtime_error("--profile-heights: \"" + item +
                               "\" is not a height; give heights above the outlet in units of D0 from 0 to 10, "
                               "e.g. 0,0.25,0.5,1");
    out.push_back(v);
  }
  if (out.empty()) throw std::runtime_error("--profile-heights: no heights; give e.g. 0,0.25,0.5,1 (units of D0)");
  return out;
}

std::uint64_t parse_seed(const std::string& t) {
  std::uint64_t seed = 0;
  if (!whole_number(t, 18, seed))
    throw std::runtime_error("--first-seed " + t + ": give a whole number from 0 to 999999999999999999");
  return seed;
}

// The scene the outlets are made from, checked for what a study needs.
LoadedScene study_scene(const StudyArgs& a) {
  LoadedScene ls = a.scene.empty() ? load_scene_string(embedded_default_scene(), "<embedded hopper_default.toml>")
                                   : load_scene_file(a.scene);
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

}  // namespace

void add_study_options(CLI::App& cmd, StudyArgs& a) {
  cmd.add_option("scene", a.scene, "Hopper or silo scene (TOML); omit for the embedded default")
      ->check(CLI::ExistingFile);
  cmd.add_option("--outlet", a.outlets, "Outlet widths: 4d,6d,8d (grain diameters) or metres")->required();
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
}

int study_command(const StudyArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  LoadedScene ls = study_scene(a);
  const Scene& base = ls.scene;
  const HopperSpec& h = *base.hopper;
  const double d = h.sizes.largest();
  const std::vector<double> widths = parse_outlet_widths(a.outlets, d, "--outlet");
  const std::vector<double> heights = parse_heights(a.profile_heights);
  const std::uint64_t first = parse_seed(a.first_seed);
  if (widths.size() * static_cast<std::size_t>(a.seeds) > kMaxReplicas)
    throw std::runtime_error("--outlet and --seeds: " + std::to_string(widths.size()) + " outlets × " +
                             std::to_string(a.seeds) + " seeds exceed the " + std::to_string(kMaxReplicas) +
                             " replicas of one run; give fewer");
  const std::string out = a.out.empty() ? "sandglass-output/" + base.name + "-study" : a.out;

  // Every (outlet, seed) pair is one replica, outlet after outlet.
  StudyReport report;
  for (int k = 0; k < a.seeds; ++k) report.seeds.push_back(first + static_cast<std::uint64_t>(k));
  std::vector<OutletGeometry> plan;
  std::vector<Scene> scenes;
  for (double w : widths) {
    plan.push_back(plan_outlet_geometry(base, w));
    const OutletGeometry& g = plan.back();
    std::printf("outlet       %s: D0 = %.4g m, hopper %.4g m wide%s, %d grains%s (bed ~%.3g m deep, %.3g D0)\n",
                outlet_label(w, d).c_str(), w, g.width, g.widened ? " (widened)" : "", g.grains,
                g.grains_added ? " (added)" : "", g.bed_depth, g.bed_depth / w);
    if (g.widened)
      report.notes.push_back(outlet_label(w, d) + ": the hopper widened from " + text(h.width) + " m to " +
                             text(g.width) + " m (" + text(kStudySizeFactor) + " D0)");
    if (g.grains_added)
      report.notes.push_back(outlet_label(w, d) + ": " + std::to_string(g.grains) + " grains (the scene has " +
                             std::to_string(h.grain_count) + ") for a bed " + text(kStudySizeFactor) + " D0 deep");
    for (std::uint64_t seed : report.seeds) scenes.push_back(outlet_scene(base, g, seed));
  }
  for (const std::string& w : ls.warnings) {
    std::fprintf(stderr, "warning: %s\n", w.c_str());
    report.notes.push_back("warning: " + w);
  }

  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  opt.precision = a.precision;
  Simulation sim(scenes, a.backend, opt);
  std::size_t grains = 0;
  for (const Scene& s : scenes) grains += s.grains.size();
  std::printf("study        %zu outlets × %d seeds = %d replicas, %zu grains, %.4g s each; backend %s, %d threads\n",
              widths.size(), a.seeds, sim.replica_count(), grains, base.end_time, sim.backend().name().c_str(),
              opt.threads);
  std::printf("output       %s/\n", out.c_str());
  std::fflush(stdout);
  ensure_directory(out);
  std::vector<std::unique_ptr<RunOutput>> outputs;
  for (int r = 0; r < sim.replica_count(); ++r) {
    const std::string dir = out + "/" + outlet_label(sim.scene(r).hopper->outlet_width, d) + "/" +
                            seed_dir_name(sim.scene(r).seed);
    outputs.push_back(std::make_unique<RunOutput>(dir, sim, false, r));
  }
  ProgressPrinter printer(stderr_is_terminal());
  sim.run(base.end_time, [&printer](const Progress& p) { printer(p); });
  printer.finish();

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<RunSummary> summaries;
  for (int r = 0; r < sim.replica_count(); ++r) {
    summaries.push_back(summarize_run(sim, wall, opt.threads, ls.warnings, r));
    outputs[r]->write_final(summaries.back());
  }
  write_file_atomically(out + "/replicas.csv", replicas_csv(summaries));

  // Per outlet: its seeds' replicas are consecutive.
  for (std::size_t o = 0; o < widths.size(); ++o) {
    std::vector<SeedRun> runs;
    const int r0 = static_cast<int>(o) * a.seeds;
    for (int r = r0; r < r0 + a.seeds; ++r)
      runs.push_back({&summaries[r], sim.fields(r),
                      sim.timeseries(r).empty() ? 0 : sim.timeseries(r).back().grains_in_hopper});
    report.outlets.push_back(summarize_outlet(plan[o], sim.scene(r0), runs, heights));
  }
  for (const OutletStudy& o : report.outlets)
    if (o.bed_depth.n && o.bed_depth.mean < kStudySizeFactor * o.geometry.outlet_width)
      report.notes.push_back(outlet_label(o.geometry.outlet_width, d) + ": the settled bed measured " +
                             text(o.bed_depth.mean) + " m deep, less than " + text(kStudySizeFactor) +
                             " D0 = " + text(kStudySizeFactor * o.geometry.outlet_width) +
                             " m (the estimate assumes a solid fraction of " + text(kNominalPacking) + ")");
  report.fits = fit_study(report.outlets, base.silo, h.thickness);
  report.scene = base.name;
  report.scene_file = base.source_path;
  report.backend = sim.backend().name();
  report.threads = opt.threads;
  report.three_d = base.silo;
  report.diameter = d;
  report.thickness = h.thickness;
  report.end_time = base.end_time;
  report.settle_time = h.settle_time;
  report.steady_after = base.steady_after;
  report.profile_heights = heights;
  report.wall_seconds = wall;
  report.steps = sim.steps();
  report.particle_steps_per_second = summaries[0].particle_steps_per_second;
  report.grains = static_cast<std::int64_t>(grains);
  write_study_files(out, report);

  // "0.1002 ± 0.0012" (mean ± standard error over seeds), the mean alone for one seed, "none" for none.
  auto pm = [](const EnsembleMean& m, double scale, const char* f) {
    if (m.n == 0) return std::string("none");
    return printf_string(f, m.mean * scale) + (m.n >= 2 ? printf_string(" ± %.2g", m.error * scale) : "");
  };
  int unstable = 0;
  for (const OutletStudy& o : report.outlets) {
    const double d0 = o.geometry.outlet_width;
    std::printf("%-12s W = %s kg/s, h/D0 = %s (free-fall), %d/%zu seeds steady\n", outlet_label(d0, d).c_str(),
                pm(o.rate, 1.0, "%.5g").c_str(), pm(o.arch_height[0], 1 / d0, "%.3f").c_str(), o.used, o.seeds.size());
    for (const SeedResult& s : o.seeds) {
      if (s.status == SeedStatus::Steady) continue;
      unstable += s.status == SeedStatus::Unstable;
      std::fprintf(stderr, "warning: %s seed %llu left out (%s): %s\n", outlet_label(d0, d).c_str(),
                   static_cast<unsigned long long>(s.seed), seed_status_name(s.status), s.note.c_str());
    }
  }
  for (const BeverlooStudyFit& b : report.fits.beverloo)
    if (b.ok)
      std::printf("Beverloo     %s: C = %.4g ± %.2g, k = %.4g ± %.2g, free exponent %.4g ± %.2g\n",
                  b.law.form().c_str(), b.fit.C, b.fit.C_err, b.fit.k, b.fit.k_err, b.fit.b_free, b.fit.b_free_err);
    else std::printf("Beverloo     %s: %s\n", b.law.form().c_str(), b.note.c_str());
  std::printf("done         %llu steps in %.1f s wall (%.3g particle-steps/s over all replicas)\n",
              static_cast<unsigned long long>(sim.steps()), wall, report.particle_steps_per_second);
  std::printf("wrote        %s/{study.md, study.csv, study.json, profiles.csv, centerline.csv, replicas.csv, "
              "outlet_*/}\n",
              out.c_str());
  return unstable ? kExitUnstable : 0;
}

}  // namespace sg::app
