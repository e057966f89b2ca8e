#include "core/stats/flow_rate.h"

#include <Eigen/Dense>
#include <cmath>

namespace sg {

namespace {

// Least-squares line through (t, m) for indices [b, e); returns slope and its standard error.
bool fit_line(const std::vector<double>& t, const std::vector<double>& m, std::size_t b, std::size_t e,
              double& slope, double& slope_se) {
  const Eigen::Index n = static_cast<Eigen::Index>(e - b);
  if (n < 2) return false;
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    a(k, 0) = 1.0;
    a(k, 1) = t[b + k] - t[b];  // shifted for conditioning
    y(k) = m[b + k];
  }
  const Eigen::Matrix2d ata = a.transpose() * a;
  if (std::abs(ata.determinant()) < 1e-300) return false;
  const Eigen::Vector2d coef = ata.ldlt().solve(a.transpose() * y);
  slope = coef(1);
  slope_se = 0;
  if (n > 2) {
    const double rss = (y - a * coef).squaredNorm();
    slope_se = std::sqrt(rss / static_cast<double>(n - 2) * ata.inverse()(1, 1));
  }
  return true;
}

}  // namespace

FlowRateEstimate estimate_flow_rate(const std::vector<double>& t, const std::vector<double>& mass, double t0,
                                    double t1, int blocks) {
  FlowRateEstimate out;
  out.window_start = t0;
  out.window_end = t1;
  std::size_t b = 0, e = 0;
  while (b < t.size() && t[b] < t0) ++b;
  e = b;
  while (e < t.size() && t[e] <= t1) ++e;
  out.samples = static_cast<int>(e - b);
  double se = 0;
  if (t1 <= t0 || !fit_line(t, mass, b, e, out.rate, se)) {
    out.note = "steady window too short: fewer than 2 samples between " + std::to_string(t0) + " s and " +
               std::to_string(t1) + " s";
    return out;
  }
  out.valid = true;
  // Block slopes.
  std::vector<double> slopes;
  const double len = (t1 - t0) / blocks;
  std::size_t k = b;
  for (int blk = 0; blk < blocks; ++blk) {
    const double hi = t0 + (blk + 1) * len;
    const std::size_t kb = k;
    while (k < e && (t[k] < hi || blk == blocks - 1)) ++k;
    double s = 0, s_se = 0;
    if (k - kb >= 3 && fit_line(t, mass, kb, k, s, s_se)) slopes.push_back(s);
  }
  if (slopes.size() >= 2) {
    double mean = 0, var = 0;
    for (double s : slopes) mean += s;
    mean /= static_cast<double>(slopes.size());
    for (double s : slopes) var += (s - mean) * (s - mean);
    var /= static_cast<double>(slopes.size() - 1);
    out.uncertainty = std::sqrt(var / static_cast<double>(slopes.size()));
    out.blocks = static_cast<int>(slopes.size());
    out.note = "uncertainty: standard error of " + std::to_string(out.blocks) + " block slopes";
  } else {
    out.uncertainty = se;
    out.note = "uncertainty: regression standard error (too few samples for blocks)";
  }
  return out;
}

}  // namespace sg
