// The fits over a study's outlets on made-up outlet means with known answers: Beverloo (2D and slot
// forms, weighted by the standard errors over seeds), the line h = a + b D0, and what is noted when an
// outlet has too few seeds.
#include "core/study/study_fits.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sg {
namespace {

constexpr double kFitD = 1e-3;  // m

BeverlooLaw law() {
  BeverlooLaw l;
  l.bulk_density = 1500;
  l.thickness = 5e-3;
  l.diameter = kFitD;
  l.gravity = 9.81;
  return l;
}

// Outlets 4, 6, 8, 10 d with W from the 2D law (C = 0.6, k = 1.4), 1 % standard errors over 4 seeds, and
// free-fall arches h = 1 mm + 0.5 D0 (± 0.1 mm).
std::vector<OutletStudy> outlets(const BeverlooLaw& l) {
  std::vector<OutletStudy> out;
  for (int ratio : {4, 6, 8, 10}) {
    OutletStudy o;
    o.geometry.outlet_width = ratio * kFitD;
    o.diameter = kFitD;
    o.gravity = l.gravity;
    const double w = l.rate(0.6, 1.4, ratio * kFitD);
    o.rate = {w, 0.01 * w, 4};
    o.mean_block_error = 0.005 * w;
    o.bulk_density = {l.bulk_density, 1.0, 4};
    o.arch_height[0] = {1e-3 + 0.5 * ratio * kFitD, 1e-4, 4};
    o.arch_height[1] = {0.9 * ratio * kFitD, 1e-4, 4};
    out.push_back(std::move(o));
  }
  return out;
}

TEST(StudyFits, RecoverTheLawAndTheLineFromExactMeans) {
  const StudyFits f = fit_study(outlets(law()), false, 5e-3);
  EXPECT_DOUBLE_EQ(f.bulk_density, 1500);
  ASSERT_EQ(f.beverloo.size(), 2u);
  const BeverlooStudyFit& b = f.beverloo[0];
  ASSERT_TRUE(b.ok) << b.note;
  EXPECT_EQ(b.law.form(), "2d");
  EXPECT_NEAR(b.fit.C, 0.6, 1e-8);
  EXPECT_NEAR(b.fit.k, 1.4, 1e-8);
  ASSERT_EQ(b.data.size(), 4u);
  EXPECT_NEAR(b.data[1].uncertainty, 0.01 * law().rate(0.6, 1.4, 6 * kFitD), 1e-15) << "weights: the se over seeds";
  EXPECT_EQ(f.beverloo[1].law.form(), "slot");
  EXPECT_TRUE(f.beverloo[1].ok) << f.beverloo[1].note;
  ASSERT_EQ(f.arch_lines.size(), 3u);
  const LineFit& h = f.arch_lines[0].fit;
  EXPECT_EQ(f.arch_lines[0].definition, "free_fall");
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.slope, 0.5, 1e-9);
  EXPECT_NEAR(h.intercept, 1e-3, 1e-12);
  EXPECT_NEAR(h.r2, 1.0, 1e-9);
  EXPECT_NEAR(h.slope_err, 1e-4 / std::sqrt(20 * kFitD * kFitD), 1e-9) << "σ/√Σ(D0 − mean)²";
  EXPECT_NEAR(f.arch_lines[1].fit.slope, 0.9, 1e-9);
  EXPECT_FALSE(f.arch_lines[2].fit.valid) << "no velocity arch anywhere";
  EXPECT_TRUE(f.notes.empty());
}

TEST(StudyFits, AnOutletWithOneSeedIsWeightedByItsBlockErrorAndTheLineUnweighted) {
  std::vector<OutletStudy> o = outlets(law());
  o[2].rate.n = 1, o[2].rate.error = 0;
  o[2].arch_height[0].n = 1;
  const StudyFits f = fit_study(o, false, 5e-3);
  ASSERT_TRUE(f.beverloo[0].ok);
  EXPECT_NEAR(f.beverloo[0].data[2].uncertainty, o[2].mean_block_error, 1e-15);
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_NE(f.notes[0].find("outlet_8d weighted by its run's block error"), std::string::npos) << f.notes[0];
  EXPECT_NE(f.notes[1].find("h fit (free_fall): unweighted"), std::string::npos) << f.notes[1];
  EXPECT_TRUE(f.arch_lines[0].error.empty());
  EXPECT_NEAR(f.arch_lines[0].fit.slope, 0.5, 1e-9) << "exact points: the same line unweighted";
}

TEST(StudyFits, TooFewOutletsAreNotFittedAndASiloGetsThe3DLaw) {
  std::vector<OutletStudy> two = outlets(law());
  two.resize(2);
  const StudyFits f = fit_study(two, false, 5e-3);
  EXPECT_FALSE(f.beverloo[0].ok);
  EXPECT_NE(f.beverloo[0].note.find("needs at least 3 outlets with a steady rate, has 2"), std::string::npos)
      << f.beverloo[0].note;
  EXPECT_TRUE(f.arch_lines[0].fit.valid) << "two points make a line";
  // No steady seed at one outlet: it is left out and named.
  std::vector<OutletStudy> gap = outlets(law());
  gap[0].rate = {};
  const StudyFits g = fit_study(gap, true, 0.0);
  ASSERT_EQ(g.beverloo.size(), 1u);
  EXPECT_EQ(g.beverloo[0].law.form(), "3d");
  EXPECT_EQ(g.beverloo[0].data.size(), 3u);
  EXPECT_NE(g.notes[0].find("outlet_4d left out"), std::string::npos) << g.notes[0];
}

}  // namespace
}  // namespace sg
