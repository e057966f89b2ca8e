// The flow-rate estimator and the steady-state detector (core/stats/flow_rate.h) on synthetic discharges
// with known answers: grains leave at the times of a Poisson process whose rate is prescribed.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/stats/flow_rate.h"

namespace sg {
namespace {

constexpr double kGrainMass = 8.4e-5;  // kg (a 4 mm glass bead)
constexpr double kEvery = 0.005;       // s between time-series rows

// Cumulative discharged mass sampled every kEvery up to t_end, grains leaving at rate(t) per second.
struct Series {
  std::vector<double> t, mass;
};
Series discharge(const std::function<double(double)>& rate, double t_end, unsigned seed) {
  std::mt19937_64 rng(seed);
  Series s;
  double m = 0;
  for (double t = 0; t <= t_end + 1e-9; t += kEvery) {
    std::poisson_distribution<int> grains(std::max(0.0, rate(t)) * kEvery);
    m += kGrainMass * grains(rng);
    s.t.push_back(t);
    s.mass.push_back(m);
  }
  return s;
}

TEST(FlowRate, RecoversAKnownSteadyRateWithinItsUncertainty) {
  const double grains_per_s = 1000;
  const Series s = discharge([&](double) { return grains_per_s; }, 5.0, 1);
  const FlowRateEstimate e = estimate_flow_rate(s.t, s.mass, 0.5, 5.0);
  ASSERT_TRUE(e.valid);
  EXPECT_EQ(e.blocks, 8);
  EXPECT_NEAR(e.rate, grains_per_s * kGrainMass, 3 * e.uncertainty);
  // Poisson noise of ~4,500 grains: 1.5 % of the rate, the block estimate must be of that order.
  EXPECT_GT(e.uncertainty, 0.3 * 0.015 * e.rate);
  EXPECT_LT(e.uncertainty, 3.0 * 0.015 * e.rate);
  EXPECT_FALSE(estimate_flow_rate(s.t, s.mass, 3.0, 3.0).valid);
}

TEST(FlowRate, SteadyStateStartsAfterTheOpeningTransient) {
  // The outlet opens at 0.5 s; the rate rises as 1 − exp(−(t − 0.5)/0.1) to 1,000 grains/s.
  const double t_open = 0.5, rise = 0.1, full = 1000;
  const auto rate = [&](double t) { return t < t_open ? 0.0 : full * (1 - std::exp(-(t - t_open) / rise)); };
  for (unsigned seed : {2u, 3u, 4u}) {
    const Series s = discharge(rate, 4.0, seed);
    const SteadyState st = detect_steady_state(s.t, s.mass, t_open, 4.0);
    ASSERT_TRUE(st.found) << st.note;
    // The first 0.1 s block after opening runs at 37 % of the full rate: never steady. By 5 rise times
    // the rate is within 1 % of its final value, which the block noise (~10 %) cannot tell apart.
    EXPECT_GE(st.start, t_open + rise) << "seed " << seed;
    EXPECT_LE(st.start, t_open + 5 * rise) << "seed " << seed;
    EXPECT_NEAR(st.rate.rate, full * kGrainMass, 3 * st.rate.uncertainty + 0.01 * full * kGrainMass);
    EXPECT_FALSE(st.drifting) << "seed " << seed;
  }
}

TEST(FlowRate, AFlowThatSlowsDownIsFlaggedAsDrifting) {
  // 1,200 grains/s falling linearly to 800 grains/s over 10 s (the drift once seen in the default scene).
  const Series s = discharge([](double t) { return 1200 - 40 * t; }, 10.0, 5);
  const SteadyState st = detect_steady_state(s.t, s.mass, 0.0, 10.0);
  ASSERT_TRUE(st.found) << st.note;
  EXPECT_TRUE(st.drifting);
  EXPECT_GT(st.first_half.rate, st.second_half.rate);
}

TEST(FlowRate, NoSteadyStateInAWindowTooShort) {
  const Series s = discharge([](double) { return 1000.0; }, 0.4, 6);
  const SteadyState st = detect_steady_state(s.t, s.mass, 0.0, 0.4);
  EXPECT_FALSE(st.found);
  EXPECT_NE(st.note.find("no steady state"), std::string::npos) << st.note;
}

}  // namespace
}  // namespace sg
