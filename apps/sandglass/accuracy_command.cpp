// `sandglass accuracy` (accuracy_command.h). The impact part reuses the benchmarks of
// `sandglass validate` (validate_cases.h) with dt set to each fraction of every scene's own T_R; the
// hopper part is core/sim/hopper_accuracy.h; the table and its Pareto front core/sim/accuracy_table.h.
//
// Index
//  [SECTION] Flags    the comma lists, checked
//  [SECTION] Impact   one row pair per (precision, dt / T_R)
//  [SECTION] Hopper   the reference run, then one row pair per (precision, dt / T_R, skin, rebuild trigger)
//  [SECTION] Output   accuracy.csv, the table, the plot
//  [SECTION] Command  the sweep (its options: accuracy_options.cpp)
#include "apps/sandglass/accuracy_command.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "apps/sandglass/embedded_files.h"
#include "apps/sandglass/validate_cases.h"
#include "core/scene/replicas.h"
#include "core/io/atomic_file.h"
#include "core/io/text.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "core/scene/time_step.h"
#include "core/sim/accuracy_table.h"
#include "core/sim/hopper_accuracy.h"
#include "core/version.h"
#include "core/sim/hopper_reference.h"

namespace sg::app {

namespace {

// ---------------------------------------------------------------------------------------------------
// [SECTION] Flags
// ---------------------------------------------------------------------------------------------------

// "0.05,0.1" → numbers in (lo, hi]; anything else names the flag and what is allowed.
std::vector<double> number_list(const std::string& flag, const std::string& list, double lo, double hi,
                                const std::string& unit) {
  std::vector<double> out;
  for (const std::string& item : split_list(list)) {
    double v = 0;
    if (!finite_number(item, v) || !(v > lo && v <= hi)) {
      std::ostringstream m;
      m << flag << ": \"" << item << "\" is not allowed; give a comma list of numbers in (" << lo << ", " << hi << "] "
        << unit;
      throw std::runtime_error(m.str());
    }
    out.push_back(v);
  }
  if (out.empty()) throw std::runtime_error(flag + ": give at least one value");
  return out;
}

std::vector<std::string> choice_list(const std::string& flag, const std::string& list,
                                     const std::vector<std::string>& allowed) {
  std::vector<std::string> out;
  for (const std::string& item : split_list(list)) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || item == a;
    if (!ok) {
      std::string names;
      for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
      throw std::runtime_error(flag + ": \"" + item + "\" is not one of " + names);
    }
    out.push_back(item);
  }
  if (out.empty()) throw std::runtime_error(flag + ": give at least one value");
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  for (const auto& s : v)
    if (s == x) return true;
  return false;
}

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string precision_of(const std::string& backend_name) { return backend_name == "cuda-float" ? "float" : "double"; }

// ---------------------------------------------------------------------------------------------------
// [SECTION] Impact
// ---------------------------------------------------------------------------------------------------

// All Chung & Ooi cases at dt = fraction × each scene's T_R: the worst relative error over the checked
// relative rows (tests 1, 2, 5, 6, 7) and the worst restitution error |e′ − e| of test 3.
std::vector<AccuracyRow> impact_rows(const std::string& backend, const std::string& precision, double fraction,
                                     const validation::Reference& ref) {
  using namespace validation;
  Rows rows;
  BackendOptions opt;
  opt.threads = 1;  // two grains gain nothing from more
  opt.precision = precision;
  Context cx{ref, backend, opt, rows, [fraction](Scene& s) { set_dt_fraction(s, fraction); }};
  std::vector<CurvePoint> curve;
  std::string backend_name;
  {
    const auto probe = make_backend(backend, validation_scene("chung_ooi_1_glass.toml"), opt);
    backend_name = probe->name();
  }
  // The whole suite takes milliseconds on a CPU: it is repeated until 0.5 s have passed (the first pass
  // untimed, as a warm-up), and the wall time is that of one pass.
  run_all_benchmarks(cx, curve);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  double wall = 0, particle_steps = 0;
  int passes = 0;
  do {
    rows = Rows{};
    curve.clear();
    run_all_benchmarks(cx, curve);
    particle_steps += rows.particle_steps;
    ++passes;
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (wall < 0.5);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  AccuracyRow worst, restitution;
  for (AccuracyRow* r : {&worst, &restitution}) {
    r->backend = backend_name;
    r->precision = precision_of(backend_name);
    r->dt_over_rayleigh = fraction;
    r->skin = validation_scene("chung_ooi_1_glass.toml").neighbor_skin;
    r->wall_seconds = wall / passes;
    r->cpu_seconds = cpu / passes;
    r->particle_steps_per_second = particle_steps / wall;
    r->error = 0;
  }
  worst.case_name = "impact";
  restitution.case_name = "impact_restitution";
  for (const Row& r : rows.rows) {
    if (!r.checked) continue;
    const bool restitution_row = r.c.test == "3";                     // |e′ − e|, an absolute error of a ratio
    if (r.kind == Tolerance::Absolute && !restitution_row) continue;  // 7a expects 0: no relative error
    AccuracyRow& into = restitution_row ? restitution : worst;
    // A pair that never separated has no error to compare: it is the worst there is.
    const double e = std::isnan(r.measured) ? INFINITY : r.error();
    if (std::abs(e) > std::abs(into.error)) {
      into.error = e;
      into.detail = "worst: test " + r.c.test + " " + r.c.material + " " + r.c.normal_force + " " + r.quantity +
                    (r.c.parameter.empty() ? "" : " at " + r.c.parameter + " = " + format_g(r.c.value));
    }
  }
  return {worst, restitution};
}

// ---------------------------------------------------------------------------------------------------
// [SECTION] Hopper
// ---------------------------------------------------------------------------------------------------

std::string read_text_file(const std::string& path) {
  std::string text;
  if (!read_whole_file(path, text)) throw std::runtime_error("accuracy: " + path + ": cannot be read");
  return text;
}

// `flush(rows so far)` runs after every hopper run, so that a sweep cut short (a time limit, a lost
// machine) still leaves every finished row on disk. The reference (run here, or read with
// --reference-from) is written to out/reference.json for later sweeps of the same configuration.
std::vector<AccuracyRow> hopper_rows(const AccuracyArgs& a, const std::string& out, const std::string& double_backend,
                                     const std::vector<std::string>& precisions, const std::vector<double>& fractions,
                                     const std::vector<double>& skins, const std::vector<double>& triggers,
                                     const std::function<void(const std::vector<AccuracyRow>&)>& flush) {
  const LoadedScene base = a.scene.empty()
                               ? load_scene_string(embedded_default_scene(), "<embedded hopper_default.toml>")
                               : load_scene_file(a.scene);
  if (const std::string w = replicas_ignored(base.scene, "accuracy"); !w.empty())
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  const HopperAccuracySize size{a.grains, a.hopper_time, a.settle_time};
  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  auto run = [&](const std::string& precision, double fraction, double skin, double trigger, int seed_offset = 0) {
    BackendOptions o = opt;
    o.precision = precision;
    Scene s = hopper_accuracy_scene(base.scene, size, fraction, skin, seed_offset);
    s.rebuild_trigger = trigger;
    std::fprintf(stderr, "accuracy: hopper, %zu grains, %s, dt = %g T_R, skin %g d, rebuild at %g skin, seed %llu ...",
                 s.grains.size(), precision.c_str(), fraction, skin, trigger, static_cast<unsigned long long>(s.seed));
    const HopperAccuracyRun r = run_hopper_accuracy(s, a.backend, o);
    std::fprintf(stderr, " %.1f s wall, W = %.5g ± %.2g kg/s, h = %.4g m\n", r.wall_seconds, r.flow_rate.rate,
                 r.flow_rate.uncertainty, r.arch_height);
    return r;
  };
  // The configuration the reference belongs to (not its dt or skin): the scene's text, the fill, the times.
  const Scene fill = hopper_accuracy_scene(base.scene, size, a.reference_dt, a.reference_skin);
  HopperReferenceKey key;
  key.scene = fill.name;
  key.scene_hash = text_hash(a.scene.empty() ? std::string(embedded_default_scene()) : read_text_file(a.scene));
  key.grains = static_cast<std::int64_t>(fill.grains.size());
  key.end_time = fill.end_time;
  key.settle_time = fill.hopper->settle_time;
  key.seed = fill.seed;
  HopperAccuracyRun ref;
  if (!a.reference_from.empty()) {
    ref = read_hopper_reference(a.reference_from, key);
    if (ref.made_by != sandglass_version())
      std::fprintf(stderr,
                   "accuracy: warning: %s was made by sandglass %s, this is %s; its key matches, so it is "
                   "used, but run it again if the physics changed in between\n",
                   a.reference_from.c_str(), ref.made_by.c_str(), sandglass_version());
    std::fprintf(stderr,
                 "accuracy: reference from %s (%s, dt = %g T_R, skin %g d, %d seed%s): W = %.5g ± %.2g kg/s, "
                 "h = %.4g m\n",
                 a.reference_from.c_str(), ref.backend.c_str(), ref.dt_over_rayleigh, ref.skin, ref.seeds,
                 ref.seeds > 1 ? "s" : "", ref.flow_rate.rate, ref.flow_rate.uncertainty, ref.arch_height);
  } else {
    std::vector<HopperAccuracyRun> refs;
    for (int k = 0; k < a.reference_seeds; ++k) refs.push_back(run("double", a.reference_dt, a.reference_skin, 0.5, k));
    ref = combine_reference_runs(refs);
  }
  if (ref.seeds > 1 && a.reference_from.empty())
    std::fprintf(stderr,
                 "accuracy: reference = mean of %d seeds: W = %.5g ± %.2g kg/s (1σ between seeds %.2g), "
                 "h = %.4g m (1σ between seeds %.2g)\n",
                 ref.seeds, ref.flow_rate.rate, ref.flow_rate.uncertainty, ref.flow_rate_scatter, ref.arch_height,
                 ref.arch_height_scatter);
  if (!ref.flow_rate.valid)
    throw std::runtime_error("accuracy: the reference run has no flow rate (" + ref.flow_rate.note +
                             "); give a longer --hopper-time");
  write_file_atomically(out + "/reference.json", hopper_reference_json(ref, key));
  std::vector<AccuracyRow> rows = hopper_accuracy_rows(ref, ref, "double", true);
  // The sweep's own double run of the reference's configuration is the reference itself: not run again.
  // dt / T_R is compared to rounding (the run reports (f T_R) / T_R), and a stored reference of another
  // backend is not this sweep's run.
  const auto is_reference = [&](const std::string& p, double f, double skin, double trigger) {
    return p == "double" && std::abs(f - ref.dt_over_rayleigh) <= 1e-9 * f &&
           std::abs(skin - ref.skin) <= 1e-9 * skin && trigger == ref.rebuild_trigger && ref.backend == double_backend;
  };
  flush(rows);
  for (const std::string& p : precisions)
    for (double f : fractions)
      for (double skin : skins)
        for (double trigger : triggers) {
          if (is_reference(p, f, skin, trigger)) continue;
          const auto more = hopper_accuracy_rows(run(p, f, skin, trigger), ref, p, false);
          rows.insert(rows.end(), more.begin(), more.end());
          flush(rows);
        }
  return rows;
}

// ---------------------------------------------------------------------------------------------------
// [SECTION] Output
// ---------------------------------------------------------------------------------------------------

// The first Python that has matplotlib: the one on PATH, else Debian's (python3-matplotlib installs
// into /usr/bin/python3, which a pyenv or virtualenv on PATH hides). "" when there is none.
std::string python_with_matplotlib() {
  for (const char* python : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(python) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0) return python;
  return "";
}

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Writes the plotting script beside the CSV and runs it when it can.
void plot(const std::string& out, bool run_it) {
  const char* script = embedded_file("plot_accuracy.py");
  if (!script) throw std::runtime_error("accuracy: plot_accuracy.py is not embedded in this binary (rebuild)");
  write_file_atomically(out + "/plot_accuracy.py", script);
  const std::string python = run_it ? python_with_matplotlib() : "";
  const std::string command = (python.empty() ? "python3" : python) + " " + shell_quoted(out + "/plot_accuracy.py") +
                              " " + shell_quoted(out + "/accuracy.csv") + " " + shell_quoted(out + "/accuracy.png");
  if (!python.empty()) {
    if (std::system(command.c_str()) != 0) throw std::runtime_error("accuracy: the plot failed: " + command);
    std::printf("plot         %s/accuracy.png\n", out.c_str());
  } else {
    std::printf("plot         not drawn (%s); draw it later with\n             %s\n",
                run_it ? "python3 with matplotlib not found" : "--no-plot", command.c_str());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// [SECTION] Command
// ---------------------------------------------------------------------------------------------------

int accuracy_command(const AccuracyArgs& a) {
  const std::vector<std::string> cases = choice_list("--cases", a.cases, {"impact", "hopper"});
  std::string why;
  const bool gpu = a.backend == "cuda" || (a.backend == "auto" && cuda_available(&why));
  const std::vector<std::string> precisions =
      choice_list("--precision", a.precisions.empty() ? (gpu ? "float,double" : "double") : a.precisions,
                  gpu ? std::vector<std::string>{"float", "double"} : std::vector<std::string>{"double"});
  const std::vector<double> fractions = number_list("--dt", a.dt_fractions, 0, 1, "T_R");
  const std::vector<double> skins = number_list("--skin", a.skins, 0, 2, "largest grain diameters");
  const std::vector<double> triggers = number_list("--rebuild", a.rebuild_triggers, 0, 1, "of the skin");
  if (!(a.reference_dt > 0 && a.reference_dt <= 1)) throw std::runtime_error("--reference-dt: must be in (0, 1] T_R");
  const std::string out = a.out.empty() ? "sandglass-output/accuracy" : a.out;
  ensure_directory(out);

  {
    BackendOptions opt;
    opt.precision = precisions.front();
    const auto probe = make_backend(a.backend, validation::validation_scene("chung_ooi_1_glass.toml"), opt);
    std::printf("accuracy     %s backend on %s\n", probe->name().c_str(), compute_device_description(*probe).c_str());
    std::fflush(stdout);
  }
  std::vector<AccuracyRow> rows;
  const auto t0 = std::chrono::steady_clock::now();
  if (contains(cases, "impact")) {
    const validation::Reference ref;
    for (const std::string& p : precisions)
      for (double f : fractions) {
        std::fprintf(stderr, "accuracy: impact benchmarks, %s, dt = %g T_R ...\n", p.c_str(), f);
        const auto more = impact_rows(a.backend, p, f, ref);
        rows.insert(rows.end(), more.begin(), more.end());
      }
  }
  if (contains(cases, "hopper")) {
    const std::vector<AccuracyRow> before = rows;
    const auto flush = [&](const std::vector<AccuracyRow>& hopper) {
      std::vector<AccuracyRow> partial = before;
      partial.insert(partial.end(), hopper.begin(), hopper.end());
      mark_pareto_front(partial);
      write_file_atomically(out + "/accuracy.csv", accuracy_csv(partial));
    };
    const auto more = hopper_rows(a, out, gpu ? "cuda-double" : "cpu", precisions, fractions, skins, triggers, flush);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  mark_pareto_front(rows);
  write_file_atomically(out + "/accuracy.csv", accuracy_csv(rows));
  std::printf("%s", accuracy_text_table(rows).c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("front        '*': no other configuration of the case is both faster and more accurate\n");
  std::printf("noise        a flow-rate error within its uncertainty (block errors of both runs) is not a "
              "measured difference\n");
  std::printf("wrote        %s/accuracy.csv (%zu rows, %.1f s wall)\n", out.c_str(), rows.size(), wall);
  plot(out, a.plot);
  return 0;
}

}  // namespace sg::app
