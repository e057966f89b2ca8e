// The statistical free-fall arch of Lin et al. (2014) from the time-averaged fields, by three
// descriptions: the iso-line free-fall fraction = λ, the iso-line contacts per grain = contact_level, and
// (for comparison) the ideal arch, a semicircle of radius D0/2. Also the centre-line free-fall test:
// below the arch a free-falling grain has v_z² = v_arch² + 2 g (h − z).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/stats/contour.h"
#include "core/stats/fields.h"

namespace sg {

struct ArchResult {
  std::string definition;     // "free_fall", "contact_number"
  double level = 0;           // iso-level used
  std::optional<Polyline> arch;  // the curve spanning the outlet, if one was found
  double height = 0;          // h: height of the arch above the outlet centre, m (NaN if none)
};

// A field of the accumulator as a contour grid; cells with fewer than min_samples grain-samples are
// masked. Axisymmetric (r–z) fields are mirrored to x = ±r so that the arch spans −D0/2 … D0/2.
enum class FieldKind { FreeFall, Contacts, VerticalVelocity };
Grid2D field_grid(const FieldAccumulator& f, FieldKind kind, int epsilon_index, double min_samples);

std::vector<ArchResult> find_arches(const FieldAccumulator& f, const StatisticsSpec& spec, double outlet_half_width);

// arch.csv: definition, level, x, z for each arch's points, and the ideal semicircle.
std::string arch_csv(const std::vector<ArchResult>& arches, double outlet_half_width);

// centerline.csv: along the centre column, z, samples, mean v_z, free-fall fraction, and below the
// free-fall arch the prediction −√(v_arch² + 2|g|(h − z)).
std::string centerline_csv(const FieldAccumulator& f, const StatisticsSpec& spec, double arch_height, double gravity);

}  // namespace sg
