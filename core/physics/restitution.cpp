#include "core/physics/restitution.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "core/physics/damped_impact.h"
#include "core/physics/material.h"

namespace sg {

namespace {

struct Impact {
  double rebound;      // rebound speed / approach speed
  double max_overlap;  // deepest x
};

Impact dimensionless_impact(double beta, NormalForceModel model) {
  // Dimensionless units: elastic force x^{3/2}, approach speed 1, so the contact lasts ≈ 3.2.
  const double c = -2.0 * std::sqrt(1.25) * beta;
  const bool clamp = model == NormalForceModel::NonAttractive;
  auto accel = [&](double x, double v) {
    if (x <= 0) return 0.0;
    const double a = -x * std::sqrt(x) - c * std::sqrt(std::sqrt(x)) * v;
    return clamp && a > 0 ? 0.0 : a;
  };
  // RK4 with a fine step; accurate to ~1e-6 in the ratio (checked against the analytic e = 1 case).
  const double h = 2e-4;
  double x = 0, v = 1, deepest = 0;
  for (int k = 0; k < 200000; ++k) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    deepest = std::max(deepest, x);
    // Separation: back at x = 0, or (non-attractive law) the force has vanished while moving apart.
    if (x <= 0 || (v < 0 && accel(x, v) == 0.0 && clamp && k > 10)) return {-v, deepest};
  }
  return {-v, deepest};
}

}  // namespace

double hertz_rebound_ratio(double beta, NormalForceModel model) { return dimensionless_impact(beta, model).rebound; }

double damped_overlap_ratio(double beta, NormalForceModel model) {
  static std::mutex mutex;
  static std::map<std::pair<double, int>, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const std::pair<double, int> key{beta, static_cast<int>(model)};
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  // The elastic impact's deepest x is (5/4)^{2/5}.
  return cache[key] = dimensionless_impact(beta, model).max_overlap / std::pow(1.25, 0.4);
}

double damping_beta_for(double e, NormalForceModel model) {
  if (e >= 1.0) return 0.0;
  if (model == NormalForceModel::Attractive) return damping_beta_from_restitution(e);
  static std::mutex mutex;
  static std::map<double, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(e); it != cache.end()) return it->second;
  // Bisection on β ∈ [−50, 0]: the rebound ratio falls monotonically as |β| grows (β = −50 gives
  // e ≈ 1e-5, below any restitution a scene may ask for).
  double lo = -50.0, hi = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (hertz_rebound_ratio(mid, model) > e) hi = mid;
    else lo = mid;
  }
  return cache[e] = 0.5 * (lo + hi);
}

}  // namespace sg
