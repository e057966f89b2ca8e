#include "core/stats/line_fit.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sg {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (x.size() != y.size() || (!sigma.empty() && sigma.size() != x.size()))
    throw std::invalid_argument("fit_line: x, y and sigma differ in length");
  const bool weighted = !sigma.empty();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("fit_line: point " + std::to_string(i) + " is not finite");
    if (weighted && !(sigma[i] > 0 && std::isfinite(sigma[i])))
      throw std::invalid_argument("fit_line: sigma of point " + std::to_string(i) + " is not > 0");
  }
  LineFit fit;
  const int n = static_cast<int>(x.size());
  fit.dof = n - 2;
  if (n < 2) {
    fit.note = "needs at least 2 points, got " + std::to_string(n);
    return fit;
  }
  // The normal equations written about the weighted mean of x (Numerical Recipes §15.2), which keeps
  // them well conditioned for x far from 0.
  double s = 0, sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) {
    const double w = weighted ? 1.0 / (sigma[i] * sigma[i]) : 1.0;
    s += w, sx += w * x[i], sy += w * y[i];
  }
  const double xm = sx / s, ym = sy / s;
  double stt = 0, sty = 0;
  for (int i = 0; i < n; ++i) {
    const double w = weighted ? 1.0 / (sigma[i] * sigma[i]) : 1.0;
    stt += w * (x[i] - xm) * (x[i] - xm);
    sty += w * (x[i] - xm) * (y[i] - ym);
  }
  if (!(stt > 0)) {
    fit.note = "the points have no spread in x";
    return fit;
  }
  fit.valid = true;
  fit.slope = sty / stt;
  fit.intercept = ym - fit.slope * xm;
  double var_b = 1.0 / stt, var_a = 1.0 / s + xm * xm / stt, cov = -xm / stt;
  double ss_tot = 0;
  for (int i = 0; i < n; ++i) {
    const double w = weighted ? 1.0 / (sigma[i] * sigma[i]) : 1.0;
    const double r = y[i] - fit.intercept - fit.slope * x[i];
    fit.chi2 += w * r * r;
    ss_tot += w * (y[i] - ym) * (y[i] - ym);
  }
  fit.r2 = ss_tot > 0 ? 1.0 - fit.chi2 / ss_tot : kNaN;
  // Unweighted: the scatter is the only error there is. Weighted: the stated σ, unless the scatter
  // exceeds them.
  double scale = 1;
  if (!weighted) scale = fit.dof > 0 ? fit.chi2 / fit.dof : kNaN;
  else if (fit.dof > 0 && fit.chi2 > fit.dof) scale = fit.chi2 / fit.dof;
  fit.scaled = weighted && scale > 1;
  var_b *= scale, var_a *= scale, cov *= scale;
  fit.slope_err = std::sqrt(var_b);
  fit.intercept_err = std::sqrt(var_a);
  fit.cov = cov;
  if (!weighted)
    fit.note = fit.dof > 0 ? "unweighted: errors from the residual scatter"
                           : "unweighted and exactly determined: no errors";
  else if (fit.scaled)
    fit.note = "weighted by 1/sigma^2; errors scaled by the reduced chi2 (scatter exceeds the stated errors)";
  else
    fit.note = fit.dof > 0 ? "weighted by 1/sigma^2; errors from the stated uncertainties"
                           : "weighted by 1/sigma^2, exactly determined: errors from the stated uncertainties";
  return fit;
}

}  // namespace sg
