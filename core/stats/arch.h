// The statistical free-fall arch of Lin et al. (2014) from the time-averaged fields, by three
// descriptions: the iso-line free-fall fraction = λ, the iso-line contacts per grain = contact_level,
// the velocity-field arch (iso-line of the mean flow's downward acceleration = acceleration_level |g|),
// and (for comparison) the ideal arch, a semicircle of radius D0/2. Also the centre-line free-fall test:
// below the arch a free-falling grain has v_z² = v_arch² + 2 g (h − z).
//
// Why the acceleration for the velocity-field arch: below the free-fall arch grains fall under gravity
// alone, so the mean flow accelerates downwards at |g|; inside the dense flow above it the contact forces
// carry most of the weight and the acceleration (the steady-state convective one, v·∇v_z) is a small
// fraction of |g|. The arch is where the mean flow's acceleration reaches half of gravity, the same level
// as the free-fall fraction's λ = 0.5. It is the acceleration of the mean field, not the mean of the
// grains' accelerations (that is the free-fall fraction's business), so it is a description from the
// velocity field alone, as a PIV measurement would give it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/stats/contour.h"
#include "core/stats/fields.h"

namespace sg {

struct ArchResult {
  std::string definition;        // "free_fall", "contact_number", "velocity"
  double level = 0;              // iso-level used
  std::optional<Polyline> arch;  // the curve spanning the outlet, if one was found
  double height = 0;             // h: height of the arch above the outlet centre, m (NaN if none)
};

// A field of the accumulator as a contour grid; cells with fewer than min_samples grain-samples are
// masked. Axisymmetric (r–z) fields are mirrored to x = ±r so that the arch spans −D0/2 … D0/2.
// HorizontalVelocity is v_x (quasi-2D) or, mirrored, ±v_r pointing away from the axis on each side.
enum class FieldKind { FreeFall, Contacts, VerticalVelocity, HorizontalVelocity };
// The index of `epsilon` in f.epsilons() (0 if it is not one of them: the loader requires it to be).
int epsilon_index(const FieldAccumulator& f, double epsilon);
Grid2D field_grid(const FieldAccumulator& f, FieldKind kind, int epsilon_index, double min_samples);

// The mean flow's downward acceleration in units of |g|, A = −(v_x ∂v_z/∂x + v_z ∂v_z/∂z) / |g|, on the
// grid of `vz` (the steady-state material derivative of v_z; A = 1 in free fall, ≈ 0 in slow dense flow).
// Derivatives are central differences between the neighbouring valid cells, one-sided where only one
// neighbour is valid; a cell without a valid neighbour along x or along z is invalid. `vx` and `vz` must
// have the same shape (throws std::invalid_argument otherwise).
Grid2D mean_flow_acceleration(const Grid2D& vx, const Grid2D& vz, double gravity);
Grid2D mean_flow_acceleration(const FieldAccumulator& f, double min_samples, double gravity);

// The free-fall, contact-number and velocity arches, in that order. `gravity` is |g|, m/s².
std::vector<ArchResult> find_arches(const FieldAccumulator& f, const StatisticsSpec& spec, double outlet_half_width,
                                    double gravity);

// The free-fall arch (level spec.level) for every ε the fields were sampled with, definition
// "free_fall_eps_<ε>": how the contour moves with the free-fall threshold ε.
std::vector<ArchResult> free_fall_arches_by_epsilon(const FieldAccumulator& f, const StatisticsSpec& spec,
                                                    double outlet_half_width);

// The seed-to-seed scatter of an arch's contour: at each x, the mean and the standard deviation (n − 1)
// of the heights z(x) of the arches that cross the vertical line x (height_at_centre(arch, x)); n counts
// them. The band of a study's statistical arch.
struct ArchBandPoint {
  double x = 0;       // m
  double mean_z = 0;  // m (NaN where no arch crosses x)
  double std_z = 0;   // m (NaN where fewer than 2 cross)
  int n = 0;
};
std::vector<ArchBandPoint> arch_band(const std::vector<Polyline>& arches, const std::vector<double>& xs);

// arch.csv: definition, level, x, z for each arch's points, and the ideal semicircle.
std::string arch_csv(const std::vector<ArchResult>& arches, double outlet_half_width);

// centerline.csv: along the centre column, z, samples, mean v_z, free-fall fraction, the mean flow's
// downward acceleration A (units of |g|), and below the free-fall arch the prediction
// −√(v_arch² + 2|g|(h − z)).
std::string centerline_csv(const FieldAccumulator& f, const StatisticsSpec& spec, double arch_height, double gravity);

}  // namespace sg
