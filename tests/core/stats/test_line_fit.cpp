// The weighted straight-line fit on made-up points with known answers.
#include "core/stats/line_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace sg {
namespace {

// y = 2 + 3x plus residuals e·(1, −2, 1), which are orthogonal to 1 and x: the fit returns a = 2, b = 3
// and χ² = 6 e²/σ² at x = −1, 0, 1.
std::vector<double> points_with(double e) { return {2 - 3 + e, 2 - 2 * e, 2 + 3 + e}; }
const std::vector<double> kX = {-1, 0, 1};

TEST(LineFit, ExactLineHasNoResidualAndRSquaredOne) {
  const LineFit f = fit_line({1, 2, 3, 4}, {5, 8, 11, 14}, {0.1, 0.2, 0.1, 0.3});
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_NEAR(f.chi2, 0.0, 1e-18);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.dof, 2);
}

TEST(LineFit, ErrorsAreTheStatedOnesUnlessTheScatterExceedsThem) {
  const double sigma = 0.5;
  // χ²/dof = 6 (0.1)² = 0.06 < 1: var b = σ²/Σ(x − x̄)² = σ²/2, var a = σ²/n = σ²/3.
  LineFit f = fit_line(kX, points_with(0.1 * sigma), {sigma, sigma, sigma});
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_NEAR(f.chi2, 0.06, 1e-12);
  EXPECT_NEAR(f.slope_err, sigma / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f.intercept_err, sigma / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(f.cov, 0.0, 1e-15);
  EXPECT_FALSE(f.scaled);
  // χ²/dof = 6: the errors grow by √6.
  f = fit_line(kX, points_with(sigma), {sigma, sigma, sigma});
  EXPECT_TRUE(f.scaled);
  EXPECT_NEAR(f.slope_err, sigma * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(f.intercept_err, sigma * std::sqrt(2.0), 1e-12);
}

TEST(LineFit, APointWithALargeErrorBarHardlyMovesTheLine) {
  const LineFit f = fit_line({0, 1, 2, 3}, {0, 1, 2, 30}, {0.01, 0.01, 0.01, 1e4});
  EXPECT_NEAR(f.slope, 1.0, 1e-6);
  EXPECT_NEAR(f.intercept, 0.0, 1e-6);
  const LineFit even = fit_line({0, 1, 2, 3}, {0, 1, 2, 30}, {});
  EXPECT_GT(even.slope, 5.0) << "unweighted, the outlier pulls the line";
  EXPECT_LT(even.r2, 1.0);
}

TEST(LineFit, UnweightedErrorsComeFromTheScatter) {
  // Residual variance χ²/dof = 6 e²; var b = s²/2.
  const double e = 0.2;
  const LineFit f = fit_line(kX, points_with(e), {});
  EXPECT_NEAR(f.slope_err, std::sqrt(6 * e * e / 2), 1e-12);
  const LineFit two = fit_line({0, 1}, {1, 3}, {});
  EXPECT_TRUE(two.valid);
  EXPECT_NEAR(two.slope, 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(two.slope_err)) << "exactly determined and unweighted: no error";
}

TEST(LineFit, TooFewPointsOrNoSpreadIsNotAFitAndBadInputThrows) {
  EXPECT_FALSE(fit_line({1}, {2}, {}).valid);
  EXPECT_FALSE(fit_line({1, 1, 1}, {2, 3, 4}, {}).valid);
  EXPECT_THROW(fit_line({1, 2}, {2}, {}), std::invalid_argument);
  EXPECT_THROW(fit_line({1, 2}, {2, 3}, {0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(fit_line({1, 2}, {2, NAN}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace sg
