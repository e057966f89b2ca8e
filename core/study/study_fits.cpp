#include "core/study/study_fits.h"

#include <stdexcept>

namespace sg {

namespace {

// The outlets' mean rates with their weights; notes for outlets left out or weighted by a block error.
std::vector<OutletRate> rates_of(const std::vector<OutletStudy>& outlets, std::vector<std::string>& notes) {
  std::vector<OutletRate> out;
  for (const OutletStudy& o : outlets) {
    if (o.rate.n == 0 || !(o.rate.mean > 0)) {
      notes.push_back("Beverloo fits: " + outlet_label(o) + " left out (no steady seed with a positive rate)");
      continue;
    }
    double sigma = o.rate.error;
    if (o.rate.n < 2 || !(sigma > 0)) {
      sigma = o.mean_block_error;
      notes.push_back("Beverloo fits: " + outlet_label(o) +
                      " weighted by its run's block error (fewer than 2 steady seeds)");
    }
    if (sigma > 0) out.push_back({o.geometry.outlet_width, o.rate.mean, sigma});
    else notes.push_back("Beverloo fits: " + outlet_label(o) + " left out (no uncertainty of its rate)");
  }
  return out;
}

BeverlooStudyFit fit_form(const std::vector<OutletRate>& data, const BeverlooLaw& law) {
  BeverlooStudyFit f;
  f.law = law;
  f.data = data;
  if (data.size() < 3) {
    f.note = "not fitted: needs at least 3 outlets with a steady rate, has " + std::to_string(data.size());
    return f;
  }
  try {
    f.fit = fit_beverloo(data, law);
    f.ok = true;
    f.note = f.fit.note;
  } catch (const std::exception& e) {  // invalid_argument (the data) or domain_error (k d reaches D0)
    f.note = std::string("not fitted: ") + e.what();
  }
  return f;
}

ArchLineFit fit_arch_line(const std::vector<OutletStudy>& outlets, int a, std::vector<std::string>& notes) {
  ArchLineFit line;
  line.definition = kArchDefinitionNames[a];
  bool weighted = true;
  for (const OutletStudy& o : outlets) {
    const EnsembleMean& h = o.arch_height[a];
    if (h.n == 0) continue;
    line.outlet_width.push_back(o.geometry.outlet_width);
    line.height.push_back(h.mean);
    line.error.push_back(h.error);
    weighted = weighted && h.n >= 2 && h.error > 0;
  }
  if (!weighted) {
    line.error.clear();
    if (!line.height.empty())
      notes.push_back(std::string("h fit (") + line.definition +
                      "): unweighted, some outlet has fewer than 2 seeds with this arch");
  }
  line.fit = fit_line(line.outlet_width, line.height, line.error);
  return line;
}

}  // namespace

StudyFits fit_study(const std::vector<OutletStudy>& outlets, bool three_d, double thickness) {
  StudyFits out;
  double rho = 0;
  int n = 0;
  for (const OutletStudy& o : outlets)
    if (o.bulk_density.n > 0 && o.bulk_density.mean > 0) rho += o.bulk_density.mean, ++n;
  out.bulk_density = n ? rho / n : 0.0;
  const std::vector<OutletRate> data = rates_of(outlets, out.notes);
  BeverlooLaw law;
  law.bulk_density = out.bulk_density;
  law.thickness = thickness;
  law.diameter = outlets.empty() ? 0.0 : outlets[0].diameter;
  law.gravity = outlets.empty() ? 9.81 : outlets[0].gravity;
  law.three_d = three_d;
  out.beverloo.push_back(fit_form(data, law));
  if (!three_d) {
    law.slot = true;
    out.beverloo.push_back(fit_form(data, law));
  }
  for (int a = 0; a < kArchDefinitions; ++a) out.arch_lines.push_back(fit_arch_line(outlets, a, out.notes));
  return out;
}

}  // namespace sg
