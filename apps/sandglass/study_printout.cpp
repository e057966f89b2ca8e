#include "apps/sandglass/study_printout.h"

#include <cstdio>

#include "core/io/text.h"
#include "core/study/study_geometry.h"

namespace sg::app {

int print_study(const StudyReport& report, double d, const std::string& out) {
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
              static_cast<unsigned long long>(report.steps), report.wall_seconds, report.particle_steps_per_second);
  std::printf("wrote        %s/{study.md, study.csv, study.json, profiles.csv, centerline.csv, replicas.csv, "
              "outlet_*/}\n",
              out.c_str());
  return unstable;
}

}  // namespace sg::app
