// One outlet's statistics on made-up runs with known answers: mean ± standard error over the steady
// seeds (a seed without a steady state left out), the arch of the ensemble-averaged fields and the band
// of the seeds' arches, the flux cross-check, the normalised profiles and the centre line.
#include "core/study/outlet_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/physics/sphere.h"
#include "support/made_up_fields.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

constexpr double kOutletCell = 1e-3;  // m
constexpr double kD0 = 8e-3;          // m: the outlet (the test hopper's, edited), 8 cells
constexpr double kGravity = 9.81;     // m/s²

// x from −12 mm to 12 mm (the bed beside the outlet, |x| > D0, is where ρ_b is measured), z from −3 mm
// to 9 mm, 12 mm thick (the test hopper's thickness).
FieldGrid outlet_grid() {
  FieldGrid g;
  g.u0 = -12e-3, g.z0 = -3e-3, g.cell = kOutletCell, g.nu = 24, g.nz = 12, g.thickness = 0.012;
  return g;
}

// A seed whose free-fall fraction falls linearly from 1 to 0 across r = R ± 1.5 mm around the outlet
// centre, so that its arch is the semicircle of radius R; φ = 0.5 everywhere, v_z = −1 m/s over the
// outlet's columns (|x| < D0/2) and 0 beside, 3 contacts per grain (no contact-number arch).
FieldAccumulator seed_fields(double radius) {
  const FieldGrid g = outlet_grid();
  test::MadeUpFields m;
  m.grains = 200;
  m.phi = [](int, int) { return 0.5; };
  m.vz = [g](int i, int) { return std::abs(g.u_centre(i)) < 0.5 * kD0 ? -1.0 : 0.0; };
  m.contacts = [](int, int) { return 3.0; };
  m.ff = [g, radius](int i, int k) {
    const double r = std::hypot(g.u_centre(i), g.z_centre(k));
    return std::clamp((radius + 1.5e-3 - r) / 3e-3, 0.0, 1.0);
  };
  return test::made_up_fields(g, m);
}

RunSummary summary(std::uint64_t seed, double rate, double error, double window_rate, bool steady) {
  RunSummary s;
  s.seed = seed;
  s.replica = static_cast<int>(seed);
  s.steady.found = steady;
  s.steady.note = "no steady state: made up";
  s.steady.rate.valid = true;
  s.steady.rate.rate = rate;
  s.steady.rate.uncertainty = error;
  s.flow_rate.valid = true;
  s.flow_rate.rate = window_rate;
  return s;
}

class OutletStatistics : public ::testing::Test {
 protected:
  OutletStatistics()
      : scene(test::load(test::edited(test::kNamedHopper, "outlet_width = 0.012", "outlet_width = 0.008"))),
        a(seed_fields(4e-3)),
        b(seed_fields(5e-3)),
        c(seed_fields(2e-3)),
        sa(summary(1, 0.10, 0.003, 0.10, true)),
        sb(summary(2, 0.12, 0.005, 0.12, true)),
        sc(summary(3, 5.0, 0.1, 5.0, false)) {
    geometry.outlet_width = kD0;
    geometry.width = 0.04;
    o = summarize_outlet(geometry, scene, {{&sa, &a, 100}, {&sb, &b, 100}, {&sc, &c, 100}}, {0.0, 0.5});
  }
  Scene scene;
  FieldAccumulator a, b, c;
  RunSummary sa, sb, sc;
  OutletGeometry geometry;
  OutletStudy o;
};

TEST_F(OutletStatistics, MeansAndStandardErrorsOverTheSteadySeedsOnly) {
  ASSERT_EQ(o.seeds.size(), 3u);
  EXPECT_EQ(o.used, 2);
  EXPECT_EQ(o.seeds[2].status, SeedStatus::NoSteadyState);
  EXPECT_EQ(o.seeds[2].note, "no steady state: made up");
  EXPECT_EQ(o.rate.n, 2);
  EXPECT_NEAR(o.rate.mean, 0.11, 1e-12);
  EXPECT_NEAR(o.rate.error, 0.01, 1e-12) << "sd 0.0141 over √2 seeds";
  EXPECT_NEAR(o.mean_block_error, 0.004, 1e-12);
  EXPECT_NEAR(o.bulk_density.mean, 0.5 * 2500, 1e-9);
  EXPECT_NEAR(o.bulk_density.error, 0.0, 1e-9);
  // The seeds' arches are the semicircles r = 4 and 5 mm.
  EXPECT_NEAR(o.seeds[0].arch_height[0], 4e-3, 1e-4);
  EXPECT_NEAR(o.seeds[1].arch_height[0], 5e-3, 1e-4);
  EXPECT_NEAR(o.arch_height[0].mean, 4.5e-3, 1e-4);
  EXPECT_NEAR(o.arch_height[0].error, 0.5e-3, 1e-4);
  EXPECT_EQ(o.arch_height[1].n, 0) << "no contact-number arch in these fields";
  // 100 grains left at φ = ρ_b/ρ_s = 0.5 over 40 mm × 12 mm.
  EXPECT_NEAR(o.bed_depth.mean, 100 * sphere_volume(2e-3) / (0.5 * 0.04 * 0.012), 1e-12);
}

TEST_F(OutletStatistics, TheStatisticalArchIsThatOfTheEnsembleAveragedFields) {
  ASSERT_TRUE(o.fields);
  EXPECT_EQ(o.fields->snapshots(), 2 * static_cast<std::size_t>(test::kMadeUpSnapshots)) << "seeds a and b only";
  ASSERT_EQ(o.ensemble_arches.size(), 3u);
  ASSERT_TRUE(o.ensemble_arches[0].arch);
  // The mean of the two ramps is 0.5 at r = (4 + 5)/2 mm.
  EXPECT_NEAR(o.ensemble_arches[0].height, 4.5e-3, 1e-4);
  EXPECT_FALSE(o.ensemble_arches[1].arch);
  // The band: at the centre the seeds' heights 4 and 5 mm, sd 0.71 mm.
  const auto& band = o.bands[0];
  ASSERT_EQ(band.size(), 41u);
  EXPECT_NEAR(band.front().x, -0.5 * kD0, 1e-15);
  EXPECT_NEAR(band.back().x, 0.5 * kD0, 1e-15);
  EXPECT_EQ(band[20].n, 2);
  EXPECT_NEAR(band[20].mean_z, 4.5e-3, 1e-4);
  EXPECT_NEAR(band[20].std_z, 1e-3 / std::sqrt(2.0), 1e-4);
}

TEST_F(OutletStatistics, FluxThroughTheOutletPlaneAgainstTheCountedRate) {
  // 8 columns of 1 mm × 12 mm at φ = 0.5, 1 m/s down: 2500 × 0.5 × 1 × 8 × 1e-3 × 0.012 kg/s.
  const double flux = 2500 * 0.5 * 8 * 1e-3 * 0.012;
  EXPECT_NEAR(o.seeds[0].field_rate, flux, 1e-12);
  EXPECT_NEAR(o.field_rate.mean, flux, 1e-12);
  EXPECT_NEAR(o.window_rate.mean, 0.11, 1e-12);
  // Per seed (0.12 − 0.10)/0.10 = 0.2 and 0: mean 0.1 ± 0.1.
  EXPECT_NEAR(o.flux_difference.mean, 0.1, 1e-9);
  EXPECT_NEAR(o.flux_difference.error, 0.1, 1e-9);
}

TEST_F(OutletStatistics, ProfilesAreNormalisedByTheOutlet) {
  ASSERT_EQ(o.profiles.size(), 2u);
  EXPECT_DOUBLE_EQ(o.profiles[1].z_over_d0, 0.5);
  const auto& p = o.profiles[0].points;  // z = 0
  ASSERT_EQ(p.size(), 24u);
  // Column 12 is centred at x = 0.5 mm: x/D0 = 1/16; v_z = −1 m/s → −1/√(g D0).
  EXPECT_NEAR(p[12].x_over_d0, 0.0625, 1e-12);
  EXPECT_NEAR(p[12].vz.mean, -1.0 / std::sqrt(kGravity * kD0), 1e-9);
  EXPECT_EQ(p[12].vz.n, 2);
  EXPECT_NEAR(p[12].vz.error, 0.0, 1e-12);
  EXPECT_NEAR(p[0].vz.mean, 0.0, 1e-12) << "beside the outlet nothing moves";
  EXPECT_NEAR(p[12].packing.mean, 0.5, 1e-12);
  EXPECT_NEAR(p[12].contacts.mean, 3.0, 1e-12);
  EXPECT_NEAR(p[12].free_fall.mean, 1.0, 1e-12) << "r = 0.7 mm is inside both arches";
  // At z = D0/2 = 4 mm, x = 0.5 mm: halfway between the rows at 3.5 and 4.5 mm, where the seeds' shares
  // are (R + 1.5 mm − r)/3 mm with R = 4 and 5 mm.
  const double r1 = std::hypot(0.5, 3.5), r2 = std::hypot(0.5, 4.5);
  auto share = [](double radius, double r) { return (radius + 1.5 - r) / 3; };
  const ProfileSample& q = o.profiles[1].points[12];
  EXPECT_NEAR(q.free_fall.mean, 0.25 * (share(4, r1) + share(4, r2) + share(5, r1) + share(5, r2)), 1e-9);
  EXPECT_NEAR(q.free_fall.error, 0.5 * (1.0 / 3), 1e-9) << "the seeds differ by 1/3 in both rows";
}

TEST_F(OutletStatistics, TheCentreLineAgainstTheFreeFallFromTheArch) {
  ASSERT_EQ(o.centerline.size(), 12u);
  const CenterlineSample& s = o.centerline[3];  // z = 0.5 mm
  EXPECT_NEAR(s.z_over_d0, 0.0625, 1e-12);
  EXPECT_NEAR(s.vz.mean, -1.0 / std::sqrt(kGravity * kD0), 1e-9);
  // −√(2 (h − z)/D0) with h the ensemble arch's ≈ 4.5 mm.
  const double h = o.ensemble_arches[0].height;
  EXPECT_NEAR(s.free_fall_prediction, -std::sqrt(2 * (h - 0.5e-3) / kD0), 1e-12);
  EXPECT_TRUE(std::isnan(o.centerline[11].free_fall_prediction)) << "above the arch there is no free fall";
}

TEST(OutletStatisticsStatus, AnUnstableSeedIsLeftOutAndNamed) {
  const Scene scene = test::load(test::edited(test::kNamedHopper, "outlet_width = 0.012", "outlet_width = 0.008"));
  const FieldAccumulator f = seed_fields(4e-3);
  RunSummary bad = summary(9, 0.1, 0.01, 0.1, true);
  bad.unstable = true;
  bad.instability = "grain 3 overlaps";
  OutletGeometry g;
  g.outlet_width = kD0;
  const OutletStudy o = summarize_outlet(g, scene, {{&bad, &f, 10}}, {0.0});
  EXPECT_EQ(o.used, 0);
  EXPECT_EQ(o.seeds[0].status, SeedStatus::Unstable);
  EXPECT_EQ(o.seeds[0].note, "stopped as unstable: grain 3 overlaps");
  EXPECT_EQ(o.rate.n, 0);
  EXPECT_FALSE(o.fields) << "no steady seed: no ensemble";
  EXPECT_TRUE(o.profiles.empty());
}

}  // namespace
}  // namespace sg
