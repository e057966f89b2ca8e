// Weighted straight-line fit y = a + b x (least squares, weights 1/σ²): how a study's arch height h
// grows with the outlet width D0 (slope b = dh/dD0, intercept a = h at D0 → 0).
#pragma once

#include <string>
#include <vector>

namespace sg {

struct LineFit {
  bool valid = false;                       // false: too few points or no spread in x (note says which)
  double slope = 0, slope_err = 0;          // b, units of y per unit of x; 1-σ
  double intercept = 0, intercept_err = 0;  // a, units of y; 1-σ
  double cov = 0;                           // covariance of a and b
  double chi2 = 0;                          // Σ ((y − a − b x)/σ)²
  int dof = 0;                              // points − 2
  double r2 = 0;        // weighted R² = 1 − Σw(y − ŷ)² / Σw(y − ȳ_w)² (NaN if all y equal)
  bool scaled = false;  // errors scaled by √(χ²/dof) because χ²/dof > 1
  std::string note;
};

// `sigma` holds one 1-σ error per point (> 0 and finite), or is empty for an unweighted fit (every
// σ = 1; the errors then come from the residual scatter alone, and need dof ≥ 1). As in fit_beverloo,
// errors are scaled by the reduced χ² where it exceeds 1. Needs ≥ 2 points with distinct x; throws
// std::invalid_argument for sizes that differ, non-finite values or a σ that is not > 0.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma);

}  // namespace sg
