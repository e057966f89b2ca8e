// study.md (study_output.h): the table a person reads first, the fits, the geometry used and the notes.
#include <cmath>

#include "core/io/text.h"
#include "core/study/study_output.h"

namespace sg {

namespace {

// "0.1002 ± 0.0012" (scaled), "0.1002" for one seed, "–" for none.
std::string pm(const EnsembleMean& m, double scale = 1.0, const char* f = "%.4g") {
  if (m.n == 0 || !std::isfinite(m.mean)) return "–";
  std::string s = printf_string(f, m.mean * scale);
  if (m.n >= 2) s += " ± " + printf_string("%.2g", m.error * scale);
  return s;
}

std::string num(double v, const char* f = "%.4g") { return std::isfinite(v) ? printf_string(f, v) : "–"; }

// A relative difference as "+1.2 ± 0.8 %".
std::string percent(const EnsembleMean& m) {
  if (m.n == 0 || !std::isfinite(m.mean)) return "–";
  return printf_string("%+.1f", 100 * m.mean) + (m.n >= 2 ? printf_string(" ± %.2g", 100 * m.error) : "") + " %";
}

std::string results_table(const StudyReport& r) {
  std::string t = "| outlet | D0/d | W (kg/s) | ρ_b (kg/m³) | h/D0 free-fall | h/D0 contact-number | h/D0 velocity | "
                  "statistical free-fall arch h/D0 | flux check (W_fields/W − 1) | steady seeds |\n"
                  "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const OutletStudy& o : r.outlets) {
    const double d0 = o.geometry.outlet_width;
    const double ens = o.ensemble_arches.empty() ? std::nan("") : o.ensemble_arches[0].height / d0;
    t += "| " + outlet_label(o) + " | " + num(d0 / o.diameter, "%.3g") + " | " + pm(o.rate) + " | " +
         pm(o.bulk_density, 1.0, "%.5g");
    for (int a = 0; a < kArchDefinitions; ++a) t += " | " + pm(o.arch_height[a], 1 / d0, "%.3f");
    t += " | " + num(ens, "%.3f") + " | " + percent(o.flux_difference) + " | " + std::to_string(o.used) + "/" +
         std::to_string(o.seeds.size()) + " |\n";
  }
  return t;
}

std::string fits_section(const StudyReport& r) {
  std::string s = "## Fits\n\n";
  s += printf_string(
      "Weighted by the per-outlet standard errors over seeds; ρ_b = %.5g kg/m³ (mean over the outlets).\n\n",
      r.fits.bulk_density);
  for (const BeverlooStudyFit& b : r.fits.beverloo) {
    s += "- Beverloo, " + b.law.form() + " form, `" + b.law.equation() + "`: ";
    if (!b.ok) {
      s += b.note + "\n";
      continue;
    }
    const BeverlooFit& f = b.fit;
    s += printf_string("C = %.4g ± %.2g, k = %.4g ± %.2g, chi²/dof = %s (%d outlets); free exponent b = %s ± %s\n", f.C,
                       f.C_err, f.k, f.k_err, f.dof > 0 ? num(f.chi2 / f.dof, "%.3g").c_str() : "n/a",
                       static_cast<int>(b.data.size()), num(f.b_free).c_str(), num(f.b_free_err, "%.2g").c_str());
  }
  for (const ArchLineFit& l : r.fits.arch_lines) {
    s += "- h = a + b D0, " + l.definition + " arch: ";
    if (!l.fit.valid) {
      s += "not fitted: " + l.fit.note + "\n";
      continue;
    }
    s += printf_string("b = %.4g ± %s, a = %.4g ± %s mm, R² = %s (%zu outlets; %s)\n", l.fit.slope,
                       num(l.fit.slope_err, "%.2g").c_str(), 1e3 * l.fit.intercept,
                       num(1e3 * l.fit.intercept_err, "%.2g").c_str(), num(l.fit.r2, "%.3f").c_str(), l.height.size(),
                       l.fit.note.c_str());
  }
  return s + "\n";
}

std::string geometry_section(const StudyReport& r) {
  std::string s = printf_string(
      "## Geometry\n\nEach outlet runs in a hopper at least %.3g D0 wide with a bed at least %.3g D0 deep (estimated "
      "at a solid fraction of %.2f; measured: the grains in the hopper at the end at the measured ρ_b).\n\n",
      r.size_factor, r.size_factor, kNominalPacking);
  s += "| outlet | hopper width (m) | height (m) | grains | bed depth estimated (m) | bed depth measured (m) | "
       "changed |\n|---|---|---|---|---|---|---|\n";
  for (const OutletStudy& o : r.outlets) {
    const OutletGeometry& g = o.geometry;
    std::string changed = g.widened ? "widened" : "";
    if (g.grains_added) changed += std::string(changed.empty() ? "" : ", ") + "grains added";
    s += "| " + outlet_label(o) + " | " + num(g.width) + " | " + num(g.height) + " | " + std::to_string(g.grains) +
         " | " + num(g.bed_depth) + " | " + pm(o.bed_depth) + " | " + (changed.empty() ? "as the scene" : changed) +
         " |\n";
  }
  return s + "\n";
}

std::string notes_section(const StudyReport& r) {
  std::string s = "## Notes\n\n";
  int n = 0;
  for (const OutletStudy& o : r.outlets)
    for (const SeedResult& seed : o.seeds) {
      if (seed.status == SeedStatus::Steady && seed.note.empty()) continue;
      const bool left_out = seed.status != SeedStatus::Steady;
      s += "- " + outlet_label(o) + ", seed " + std::to_string(seed.seed) + ": " +
           (left_out ? std::string(seed_status_name(seed.status)) + ", left out of the means: " : std::string()) +
           seed.note + "\n";
      ++n;
    }
  for (const std::string& note : r.fits.notes) s += "- " + note + "\n", ++n;
  for (const std::string& note : r.notes) s += "- " + note + "\n", ++n;
  if (n == 0) s += "- every replica reached a steady discharge; none was left out\n";
  return s + "\n";
}

}  // namespace

std::string study_markdown(const StudyReport& r) {
  std::string s = "# Study: " + r.scene + "\n\n";
  s += printf_string(
      "Scene `%s`, backend %s (%d thread%s%s): %zu outlets × %zu seeds = %zu replicas %s, %lld grains, "
      "%.4g s simulated (the outlet opens at %.4g s; the fields and the flux check from %.4g s), %.1f s wall.\n\n",
      r.scene_file.c_str(), r.backend.c_str(), r.threads, r.threads == 1 ? "" : "s", r.ranks > 1 ? " per rank" : "",
      r.outlets.size(), r.seeds.size(), r.outlets.size() * r.seeds.size(),
      r.ranks > 1 ? printf_string("split over %d MPI ranks", r.ranks).c_str() : "in one run",
      static_cast<long long>(r.grains), r.end_time, r.settle_time, r.settle_time + r.steady_after, r.wall_seconds);
  s += "## Results\n\n" + results_table(r) + "\n";
  s += "Mean ± standard error of the mean over the seeds whose discharge became steady (W over the detected steady "
       "window; ρ_b of the bed beside the outlet; h of each seed's arch above the outlet centre). The statistical "
       "arch is the free-fall arch of the fields averaged over those seeds; `outlet_*/arch_band.csv` holds its "
       "seed-to-seed band. The flux check compares the mass flux through the outlet plane from the fields with "
       "the counted rate over the same window.\n\n";
  return s + fits_section(r) + geometry_section(r) + notes_section(r);
}

}  // namespace sg
