#include "apps/sandglass/sweep_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/sandglass/cli_checks.h"
#include "core/scene/replicas.h"
#include "core/io/atomic_file.h"
#include "core/io/output_writes.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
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

}  // namespace

void add_sweep_options(CLI::App& cmd, SweepArgs& a) {
  cmd.add_option("scene", a.scene, "Hopper or silo scene (TOML); omit for the embedded default")
      ->check(CLI::ExistingFile);
  cmd.add_option("--outlet", a.outlets, "Outlet widths: 4d,6d,8d (grain diameters) or metres")->required();
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--precision", a.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd.add_option("--out", a.out, "Output folder (default sandglass-output/<scene>-sweep)");
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--time", a.time, "Simulated time of each run, s (default: the scene's)")->check(kPositive);
}

int sweep_command(const SweepArgs& a) {
  const LoadedScene base = a.scene.empty()
                               ? load_scene_string(embedded_default_scene(), "<embedded hopper_default.toml>")
                               : load_scene_file(a.scene);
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
  ensure_directory(out);
  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  opt.tune_threads = a.threads <= 0;  // none given: follow the machine's load (thread_tuner.h)
  opt.precision = a.precision;

  std::vector<OutletRate> rates;
  double rho_sum = 0;
  std::string table = "outlet_width_m,outlet_over_d,flow_rate_kg_s,uncertainty_kg_s,bulk_density_kg_m3,"
                      "free_fall_arch_h_m,h_over_D0,contact_arch_h_m,velocity_arch_h_m,velocity_h_over_D0\n";
  const double g = std::sqrt(glm::dot(base.scene.gravity, base.scene.gravity));
  for (double w : widths) {
    Scene s = base.scene;
    set_outlet_width(s, w);
    if (a.time > 0) s.end_time = a.time;
    const std::string dir = "/" + outlet_label(w, d);
    std::fprintf(stderr, "sweep: D0 = %.4g m (%.3g d) ...\n", w, w / d);
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(s, a.backend, opt);
    RunOutput output(out + dir, sim, false);
    sim.run(s.end_time, nullptr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const RunSummary sum = summarize_run(sim, wall, opt.threads, {});
    output.write_final(sum);
    for (const auto& warning : sum.warnings) std::fprintf(stderr, "warning: D0 = %.3g d: %s\n", w / d, warning.c_str());
    if (!sum.flow_rate.valid)
      throw std::runtime_error("sweep: no steady flow rate for D0 = " + std::to_string(w) + ": " + sum.flow_rate.note);
    const double rho = sim.fields() ? bulk_density(*sim.fields(), s) : 0.0;
    const auto arches = sim.fields() ? find_arches(*sim.fields(), s.statistics, 0.5 * w, g) : std::vector<ArchResult>{};
    const double hff = arches.empty() ? NAN : arches[0].height, hc = arches.empty() ? NAN : arches[1].height;
    const double hv = arches.empty() ? NAN : arches[2].height;
    rates.push_back({w, sum.flow_rate.rate, sum.flow_rate.uncertainty});
    rho_sum += rho;
    char line[256];
    std::snprintf(line, sizeof line, "%.6g,%.4g,%.6g,%.3g,%.5g,%.5g,%.4g,%.5g,%.5g,%.4g\n", w, w / d,
                  sum.flow_rate.rate, sum.flow_rate.uncertainty, rho, hff, hff / w, hc, hv, hv / w);
    table += line;
    std::printf("D0 = %.3g d: W = %.5g ± %.2g kg/s, rho_b = %.5g kg/m3, h = %.4g m (h/D0 = %.3f; contact %.3f, "
                "velocity %.3f)\n",
                w / d, sum.flow_rate.rate, sum.flow_rate.uncertainty, rho, hff, hff / w, hc / w, hv / w);
    std::fflush(stdout);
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
