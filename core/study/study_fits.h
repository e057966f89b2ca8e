// The fits of a study over its outlets, each weighted by the per-outlet standard errors over seeds:
// Beverloo's law (fit_beverloo: the 2D form and the slot form for quasi-2D hoppers, the 3D form for
// silos) and, per arch definition, the straight line h = a + b D0 (fit_line).
//
// Where an outlet has fewer than 2 steady seeds it has no standard error: its rate is weighted by the
// mean block error of its one run instead (an underestimate of the seed-to-seed scatter,
// docs/accuracy.md), and a line fit of h is made unweighted. The notes say so.
#pragma once

#include <string>
#include <vector>

#include "core/stats/beverloo.h"
#include "core/stats/line_fit.h"
#include "core/study/outlet_statistics.h"

namespace sg {

struct BeverlooStudyFit {
  BeverlooLaw law;
  std::vector<OutletRate> data;  // the outlets fitted: mean W and its weight σ
  bool ok = false;               // false: not fitted (note says why)
  BeverlooFit fit;
  std::string note;
};

struct ArchLineFit {
  std::string definition;                           // kArchDefinitionNames
  std::vector<double> outlet_width, height, error;  // the points: D0 (m), mean h (m), its σ (m; empty: none)
  LineFit fit;                                      // h = intercept + slope D0: slope dimensionless, intercept m
};

struct StudyFits {
  double bulk_density = 0;                 // ρ_b of the laws: mean over the outlets, kg/m³
  std::vector<BeverlooStudyFit> beverloo;  // "2d" and "slot" (quasi-2D) or "3d" (silo)
  std::vector<ArchLineFit> arch_lines;     // one per arch definition
  std::vector<std::string> notes;          // outlets weighted by block errors, left out, …
};

// `three_d`: the outlets are a silo's; `thickness` the quasi-2D hopper's T, m.
StudyFits fit_study(const std::vector<OutletStudy>& outlets, bool three_d, double thickness);

}  // namespace sg
