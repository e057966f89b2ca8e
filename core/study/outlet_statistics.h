// One outlet of a study: its seeds' results and their statistics (mean ± standard error over the seeds
// that reached a steady discharge), the statistical arch of the ensemble-averaged fields with the
// seed-to-seed band of its contour, the normalised horizontal and centre-line profiles, and the
// mass-flux cross-check.
//
// Which seeds count: a replica stopped as unstable, or one whose discharge never became steady (no
// steady state detected, or no flow rate), is flagged and left out of every mean and of the ensemble
// fields; the report names it and why.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/replica_output.h"
#include "core/sim/run_summary.h"
#include "core/stats/arch.h"
#include "core/stats/fields.h"
#include "core/study/study_geometry.h"

namespace sg {

// The arch definitions of find_arches(), in its order.
constexpr int kArchDefinitions = 3;
extern const std::array<const char*, kArchDefinitions> kArchDefinitionNames;  // free_fall, contact_number, velocity

enum class SeedStatus { Steady, NoSteadyState, Unstable };
const char* seed_status_name(SeedStatus s);  // "steady", "no_steady_state", "unstable"

// What the study takes from one (outlet, seed) replica of the run.
struct SeedRun {
  const RunSummary* summary = nullptr;
  const FieldAccumulator* fields = nullptr;  // null: the run has no statistics
  std::int64_t grains_in_hopper = 0;         // at the end of the run
};

// One seed's numbers.
struct SeedResult {
  std::uint64_t seed = 0;
  int replica = 0;
  SeedStatus status = SeedStatus::Steady;
  std::string note;                                    // why it is left out, or its warnings (a drifting rate)
  double rate = 0, rate_error = 0;                     // W over the detected steady window and its block error, kg/s
  double window_rate = 0;                              // W over the fields' window (from flow.steady_after on), kg/s
  double field_rate = 0;                               // W from the fields through the outlet plane, kg/s
  double bulk_density = 0;                             // kg/m³
  std::array<double, kArchDefinitions> arch_height{};  // h above the outlet centre, m (NaN: no arch)
  double bed_depth = 0;  // grains in the hopper at the end / (ρ_b/ρ_s × cross-section), m
};

// Mean ± standard error over seeds of one point of a profile.
struct ProfileSample {
  double x_over_d0 = 0;  // x/D0 (r/D0 for silos)
  EnsembleMean vz;       // v_z / √(g D0)
  EnsembleMean packing, free_fall, contacts;
};
struct HorizontalProfile {
  double z_over_d0 = 0;  // height above the outlet / D0
  std::vector<ProfileSample> points;
};
// The centre column (x = 0, or the innermost ring): v_z/√(g D0) over seeds against the free fall from
// rest at the ensemble's free-fall arch, v_z = −√(2 g (h − z)) (NaN above h).
struct CenterlineSample {
  double z_over_d0 = 0;
  EnsembleMean vz, free_fall;
  double free_fall_prediction = 0;  // −√(2 (h − z)/D0), the prediction in units of √(g D0)
};

struct OutletStudy {
  OutletGeometry geometry;
  double diameter = 0;       // d, the largest grain diameter, m
  double grain_density = 0;  // ρ_s, kg/m³
  double gravity = 0;        // |g|, m/s²
  StatisticsSpec statistics;
  std::vector<SeedResult> seeds;
  int used = 0;  // seeds with status Steady

  // Over the used seeds.
  EnsembleMean rate, window_rate, field_rate, bulk_density, bed_depth;
  EnsembleMean flux_difference;                            // (W_fields − W_window) / W_window per seed
  double mean_block_error = 0;                             // mean of the used seeds' block errors of W, kg/s
  std::array<EnsembleMean, kArchDefinitions> arch_height;  // m

  // The ensemble-averaged fields (the used seeds' sums) and their arches; empty when no seed is used.
  std::unique_ptr<FieldAccumulator> fields;
  std::vector<ArchResult> ensemble_arches;                         // find_arches() of `fields`
  std::array<std::vector<ArchBandPoint>, kArchDefinitions> bands;  // the seeds' contours around x
  std::vector<HorizontalProfile> profiles;                         // one per profile height
  std::vector<CenterlineSample> centerline;
};

// "6 d" and so on: the outlet's width in grain diameters, as the study's tables name it.
inline std::string outlet_label(const OutletStudy& o) { return outlet_label(o.geometry.outlet_width, o.diameter); }

// The outlet's statistics from its seeds' runs, all of `scene`'s geometry (one of the outlet's replica
// scenes). `profile_heights` are in units of D0 above the outlet.
OutletStudy summarize_outlet(const OutletGeometry& geometry, const Scene& scene, const std::vector<SeedRun>& runs,
                             const std::vector<double>& profile_heights);

}  // namespace sg
