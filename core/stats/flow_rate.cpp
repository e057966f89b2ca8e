#include "core/stats/flow_rate.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

namespace sg {

namespace {

// Least-squares line through (t, m) for indices [b, e); returns slope and its standard error.
bool fit_window(const std::vector<double>& t, const std::vector<double>& m, std::size_t b, std::size_t e, double& slope,
                double& slope_se) {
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

FlowRateEstimate estimate_flow_rate(const std::vector<double>& t, const std::vector<double>& mass, double t0, double t1,
                                    int blocks) {
  FlowRateEstimate out;
  out.window_start = t0;
  out.window_end = t1;
  std::size_t b = 0, e = 0;
  while (b < t.size() && t[b] < t0) ++b;
  e = b;
  while (e < t.size() && t[e] <= t1) ++e;
  out.samples = static_cast<int>(e - b);
  double se = 0;
  if (t1 <= t0 || !fit_window(t, mass, b, e, out.rate, se)) {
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
    if (k - kb >= 3 && fit_window(t, mass, kb, k, s, s_se)) slopes.push_back(s);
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

namespace {
// Least-squares slope over t ∈ [a, b); false with fewer than 3 samples there.
bool slope_between(const std::vector<double>& t, const std::vector<double>& m, double a, double b, double& slope) {
  std::size_t i = 0;
  while (i < t.size() && t[i] < a) ++i;
  std::size_t e = i;
  while (e < t.size() && t[e] < b) ++e;
  double se = 0;
  return e - i >= 3 && fit_window(t, m, i, e, slope, se);
}
}  // namespace

SteadyState detect_steady_state(const std::vector<double>& t, const std::vector<double>& mass, double t_open,
                                double t_end, double block) {
  SteadyState out;
  out.block = block;
  constexpr int kMinRest = 4;  // blocks after the first that the first is compared with
  for (double ts = t_open; ts + (kMinRest + 1) * block <= t_end + 1e-9; ts += 0.5 * block) {
    const int n = static_cast<int>(std::floor((t_end - ts) / block + 1e-9));
    std::vector<double> rates;
    for (int b = 0; b < n; ++b) {
      double w = 0;
      if (!slope_between(t, mass, ts + b * block, ts + (b + 1) * block, w)) break;
      rates.push_back(w);
    }
    if (static_cast<int>(rates.size()) < kMinRest + 1) break;  // too few samples per block
    const std::size_t rest = rates.size() - 1;
    double mean = 0, var = 0;
    for (std::size_t b = 1; b < rates.size(); ++b) mean += rates[b];
    mean /= static_cast<double>(rest);
    for (std::size_t b = 1; b < rates.size(); ++b) var += (rates[b] - mean) * (rates[b] - mean);
    const double sd = std::sqrt(var / static_cast<double>(rest - 1));
    if (std::abs(rates[0] - mean) > 2 * sd * std::sqrt(1 + 1.0 / static_cast<double>(rest))) continue;
    out.found = true;
    out.start = ts;
    break;
  }
  char why[200];
  if (!out.found) {
    std::snprintf(why, sizeof why,
                  "no steady state: no start after %.3f s whose first %.3g s block agrees with at least %d later ones "
                  "before %.3f s",
                  t_open, block, kMinRest, t_end);
    out.note = why;
    return out;
  }
  std::snprintf(why, sizeof why,
                "earliest start whose first %.3g s block rate is within 2 sd of the later blocks' rates", block);
  out.note = why;
  out.rate = estimate_flow_rate(t, mass, out.start, t_end);
  const double mid = 0.5 * (out.start + t_end);
  out.first_half = estimate_flow_rate(t, mass, out.start, mid, 4);
  out.second_half = estimate_flow_rate(t, mass, mid, t_end, 4);
  const double sigma = std::hypot(out.first_half.uncertainty, out.second_half.uncertainty);
  out.drifting = out.first_half.valid && out.second_half.valid &&
                 std::abs(out.second_half.rate - out.first_half.rate) > 2 * sigma;
  return out;
}

}  // namespace sg
