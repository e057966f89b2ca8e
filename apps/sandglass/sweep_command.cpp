#include "apps/sandglass/sweep_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "apps/sandglass/cli_checks.h"
#include "apps/sandglass/interrupts.h"
#include "apps/sandglass/output_folder.h"
#include "apps/sandglass/study_checkpoints.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "core/io/output_writes.h"
#include "core/io/text.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/replicas.h"
#include "core/scene/scene_loader.h"
#include "core/sim/run_output.h"
#include "core/sim/run_summary.h"
#include "core/stats/arch.h"
#include "core/stats/beverloo.h"
#include "core/stats/field_measures.h"
#include "core/study/study_geometry.h"

namespace sg::app {

namespace {

// "4d,6d,0.03" → widths in m ("d" = largest grain diameter); at least 3 for the fit.
std::vector<double> parse_outlets(const std::string& list, double d) {
  std::vector<double> out = parse_outlet_widths(list, d, "--outlet");
  if (out.size() < 3) throw std::runtime_error("--outlet: give at least 3 widths for the Beverloo fit");
  return out;
}

// One outlet's row of sweep.csv, and what the fit takes of it.
struct OutletResult {
  double width = 0, rate = 0, uncertainty = 0;            // m, kg/s, kg/s
  double bulk_density = 0;                                // kg/m³
  double free_fall = NAN, contact = NAN, velocity = NAN;  // the arches' heights, m
};

std::string table_row(const OutletResult& r, double d) {
  const double w = r.width;
  return printf_string("%.6g,%.4g,%.6g,%.3g,%.5g,%.5g,%.4g,%.5g,%.5g,%.4g\n", w, w / d, r.rate, r.uncertainty,
                       r.bulk_density, r.free_fall, r.free_fall / w, r.contact, r.velocity, r.velocity / w);
}

void print_row(const OutletResult& r, double d) {
  const double w = r.width;
  std::printf("D0 = %.3g d: W = %.5g ± %.2g kg/s, rho_b = %.5g kg/m3, h = %.4g m (h/D0 = %.3f; contact %.3f, "
              "velocity %.3f)\n",
              w / d, r.rate, r.uncertainty, r.bulk_density, r.free_fall, r.free_fall / w, r.contact / w,
              r.velocity / w);
  std::fflush(stdout);
}

// The checkpoint's flags: the sweep's, the outlet running (its index) and the results of those before
// it, each as hexadecimal floats ("%a": the exact bits, so that the resumed table and fit are the same).
std::string sweep_flags(const SweepArgs& a, const std::string& backend_name, std::size_t outlet,
                        const std::vector<OutletResult>& done) {
  CommandFlags f;
  f["outlets"] = a.outlets;
  std::string precision = a.precision;
  backend_flags(backend_name, f["backend"], precision);
  f["precision"] = precision;
  f["threads"] = std::to_string(a.threads);
  f["time"] = printf_string("%.17g", a.time);
  if (!a.checkpoint_every.empty()) f["checkpoint_every"] = a.checkpoint_every;
  f["outlet"] = std::to_string(outlet);
  for (std::size_t k = 0; k < done.size(); ++k) {
    const OutletResult& r = done[k];
    f["done_" + std::to_string(k)] = printf_string("%a,%a,%a,%a,%a,%a,%a", r.width, r.rate, r.uncertainty,
                                                   r.bulk_density, r.free_fall, r.contact, r.velocity);
  }
  return command_flags_text("sweep", f);
}

OutletResult recorded_result(const CommandResume& r, std::size_t k) {
  const std::string& text = r.flag("done_" + std::to_string(k));
  double v[7];
  const char* at = text.c_str();
  for (int i = 0; i < 7; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(at, &end);
    if (end == at || (*end != (i < 6 ? ',' : '\0')))
      throw std::runtime_error(r.checkpoint.path + ": the checkpoint's sweep results (done_" + std::to_string(k) +
                               ") are not this build's; start the sweep again");
    at = end + (i < 6);
  }
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
}

// The sweep of `r` as it was started, with the --threads and --checkpoint-every of `given`.
SweepArgs resumed_sweep(const SweepArgs& given, const CommandResume& r) {
  refuse_changes_on_resume("sweep", given.given, given.scene);
  SweepArgs a;
  try {
    a.outlets = r.flag("outlets");
    a.backend = r.flag("backend");
    a.precision = r.flag("precision");
    a.threads = given.threads > 0 ? given.threads : std::stoi(r.flag("threads"));
    a.time = std::stod(r.flag("time"));
  } catch (const std::logic_error&) {  // std::stoi and std::stod: not a number
    throw std::runtime_error(r.checkpoint.path + ": the checkpoint's sweep flags are not this build's; start the "
                                                 "sweep again");
  }
  a.checkpoint_every = !given.checkpoint_every.empty()     ? given.checkpoint_every
                       : r.flags.count("checkpoint_every") ? r.flag("checkpoint_every")
                                                           : "";
  a.out = a.resume = given.resume;
  return a;
}

}  // namespace

void add_sweep_options(CLI::App& cmd, SweepArgs& a) {
  cmd.add_option("scene", a.scene, "Hopper or silo scene (TOML); omit for the embedded default")
      ->check(CLI::ExistingFile);
  cmd.add_option("--outlet", a.outlets,
                 "Outlet widths: 4d,6d,8d (grain diameters) or metres, at least 3 (needed unless --resume)");
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--precision", a.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd.add_option("--out", a.out, "Output folder (default sandglass-output/<scene>-sweep)");
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--time", a.time, "Simulated time of each run, s (default: the scene's)")->check(kPositive);
  add_resume_options(cmd, "sweep", a.overwrite, a.resume, a.checkpoint_every, a.given);
}

int sweep_command(const SweepArgs& given) {
  SweepArgs a = given;
  std::optional<CommandResume> resume;
  std::string scene_text, scene_source;
  if (!given.resume.empty()) {
    resume = read_command_checkpoint("sweep", given.resume);
    a = resumed_sweep(given, *resume);
    scene_text = resume->checkpoint.recipe.scene_text, scene_source = resume->checkpoint.recipe.scene_source;
  } else {
    if (a.outlets.empty())
      throw std::runtime_error("--outlet: give at least 3 outlet widths, e.g. --outlet 4d,6d,8d (grain diameters), or "
                               "--resume DIR to continue a sweep");
    read_scene_text(a.scene, scene_text, scene_source);
  }
  const LoadedScene base = load_scene_string(scene_text, scene_source);
  if (const std::string w = replicas_ignored(base.scene, "sweep"); !w.empty())
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!base.scene.hopper)
    throw std::runtime_error("sweep: " + base.scene.source_path + " is not a hopper or silo scene");
  const HopperSpec& h = *base.scene.hopper;
  const double d = h.sizes.largest();
  const std::vector<double> widths = parse_outlets(a.outlets, d);
  // The scene's own rule for hopper.outlet_width, before any run: not after the runs, in the fit.
  for (double w : widths)
    if (!(w < h.width))
      throw std::runtime_error("--outlet: " + outlet_label(w, d).substr(7) + " (" + std::to_string(w) +
                               " m) is not smaller than the hopper's width (" + std::to_string(h.width) + " m)");
  const std::string out = a.out.empty() ? "sandglass-output/" + base.scene.name + "-sweep" : a.out;
  const FolderLock lock(out);  // one command per folder; also the check that it can be written
  prepare_output_folder(out, "sweep", a.overwrite, resume.has_value());
  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  opt.tune_threads = a.threads <= 0;  // none given: follow the machine's load (thread_tuner.h)
  opt.precision = a.precision;
  CommandCheckpoints checkpoints(out, scene_source, scene_text,
                                 command_cadence(base.scene.checkpoint_every, a.checkpoint_every),
                                 resume ? resume->checkpoint.recipe.wall_seconds : 0.0);

  // The outlets done before the checkpoint: their rows again, from its exact values.
  std::vector<OutletResult> done;
  std::size_t first = 0;
  if (resume) {
    try {
      first = std::stoul(resume->flag("outlet"));
    } catch (const std::logic_error&) {
      first = widths.size();
    }
    if (first >= widths.size())
      throw std::runtime_error(resume->checkpoint.path + ": the checkpoint's outlet is not one of the sweep's");
    for (std::size_t k = 0; k < first; ++k) print_row(done.emplace_back(recorded_result(*resume, k)), d);
  }
  const double g = std::sqrt(glm::dot(base.scene.gravity, base.scene.gravity));
  const InterruptGuard interrupts;
  for (std::size_t k = first; k < widths.size(); ++k) {
    const double w = widths[k];
    Scene s = base.scene;
    set_outlet_width(s, w);
    if (a.time > 0) s.end_time = a.time;
    const std::string dir = out + "/" + outlet_label(w, d);
    std::fprintf(stderr, "sweep: D0 = %.4g m (%.3g d) ...\n", w, w / d);
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(s, a.backend, opt);
    const bool restoring = resume && k == first;
    RunOutput output(dir, sim, false, 0, restoring);
    if (restoring) restore_checkpoint(resume->checkpoint, sim, {&output});
    checkpoints.attach(sim, {&output}, sweep_flags(a, sim.backend().name(), k, done));
    if (restoring)
      std::printf("resumed      from %s at t = %.6g s of outlet %s\n", resume->checkpoint.path.c_str(),
                  static_cast<double>(sim.steps()) * s.dt, outlet_label(w, d).c_str());
    if (k == first) std::printf("checkpoint   %s, %s\n", checkpoints.path().c_str(), checkpoints.cadence().c_str());
    else checkpoints.write(false);  // the outlets before are done: a kill from here on keeps them
    std::fflush(stdout);
    sim.watch_stop_flag(interrupts.flag());
    sim.run(
        s.end_time, [&checkpoints](const Progress&) { checkpoints.poll(); }, kCheckpointPollSeconds);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (interrupts.signal()) {
      checkpoints.write(true);
      sim.finish();
      RunSummary sum = summarize_run(sim, wall, opt.threads, {});
      sum.interrupted = true;
      output.write_final(sum);
      std::fprintf(stderr,
                   "interrupted  at t = %.6g s of %.6g of %s (outlet %zu of %zu): checkpoint %s\n"
                   "             continue with: sandglass sweep --resume %s\n",
                   sum.simulated_time, s.end_time, outlet_label(w, d).c_str(), k + 1, widths.size(),
                   checkpoints.path().c_str(), out.c_str());
      return exit_code_for_signal(interrupts.signal());
    }
    if (k + 1 == widths.size()) checkpoints.write(false);  // the end: a --resume finds it complete
    RunSummary sum = summarize_run(sim, wall, opt.threads, {});
    if (restoring) sum.resumed_from = resume->checkpoint.recipe.time;
    output.write_final(sum);
    for (const auto& warning : sum.warnings) std::fprintf(stderr, "warning: D0 = %.3g d: %s\n", w / d, warning.c_str());
    if (!sum.flow_rate.valid)
      throw std::runtime_error("sweep: no steady flow rate for D0 = " + std::to_string(w) + ": " + sum.flow_rate.note);
    OutletResult r;
    r.width = w, r.rate = sum.flow_rate.rate, r.uncertainty = sum.flow_rate.uncertainty;
    r.bulk_density = sim.fields() ? bulk_density(*sim.fields(), s) : 0.0;
    const auto arches = sim.fields() ? find_arches(*sim.fields(), s.statistics, 0.5 * w, g) : std::vector<ArchResult>{};
    if (!arches.empty()) r.free_fall = arches[0].height, r.contact = arches[1].height, r.velocity = arches[2].height;
    print_row(done.emplace_back(r), d);
  }

  std::string table = "outlet_width_m,outlet_over_d,flow_rate_kg_s,uncertainty_kg_s,bulk_density_kg_m3,"
                      "free_fall_arch_h_m,h_over_D0,contact_arch_h_m,velocity_arch_h_m,velocity_h_over_D0\n";
  std::vector<OutletRate> rates;
  double rho_sum = 0;
  for (const OutletResult& r : done) {
    table += table_row(r, d);
    rates.push_back({r.width, r.rate, r.uncertainty});
    rho_sum += r.bulk_density;
  }
  write_file_atomically(out + "/sweep.csv", table);
  BeverlooLaw law;
  law.bulk_density = rho_sum / static_cast<double>(widths.size());
  law.thickness = h.thickness;
  law.diameter = d;
  law.gravity = g;
  law.three_d = h.shape == HopperSpec::Shape::Cylinder;
  const BeverlooFit fit = fit_beverloo(rates, law);
  OutputWrites writes;  // one file that cannot be written must not cost the other
  writes.attempt(out + "/beverloo.csv",
                 [&] { write_file_atomically(out + "/beverloo.csv", beverloo_csv(rates, fit, law)); });
  writes.attempt(out + "/beverloo.json",
                 [&] { write_file_atomically(out + "/beverloo.json", beverloo_json(rates, fit, law)); });
  writes.finish();
  std::printf("Beverloo     %s: C = %.4g ± %.2g, k = %.4g ± %.2g (chi2/dof = %.3g); free exponent b = %.4g ± %.2g\n",
              law.equation().c_str(), fit.C, fit.C_err, fit.k, fit.k_err, fit.dof ? fit.chi2 / fit.dof : 0.0,
              fit.b_free, fit.b_free_err);
  std::printf("wrote        %s/{sweep.csv, beverloo.csv, beverloo.json, outlet_*/}\n", out.c_str());
  return 0;
}

}  // namespace sg::app
