// Mass flow rate over a steady window, from the cumulative discharged mass M(t).
#pragma once

#include <string>
#include <vector>

namespace sg {

struct FlowRateEstimate {
  bool valid = false;
  double rate = 0;          // least-squares slope dM/dt over the window, kg/s
  double uncertainty = 0;   // standard error of the rate from block slopes, kg/s
  double window_start = 0;  // s
  double window_end = 0;    // s
  int samples = 0;          // points in the window
  int blocks = 0;           // blocks used for the uncertainty
  std::string note;         // why it is not valid, or how the uncertainty was obtained
};

// Fit M(t) = a + W t on t ∈ [t0, t1] (least squares). The uncertainty is the standard error of the
// slopes of `blocks` equal-length sub-windows (blocks that see a few grains each are what a steady
// but granular flow gives; their scatter is the honest error). With fewer than 2 usable blocks it
// falls back to the regression's standard error.
FlowRateEstimate estimate_flow_rate(const std::vector<double>& t, const std::vector<double>& mass, double t0,
                                    double t1, int blocks = 8);

// Where the steady discharge starts, from M(t) after the outlet opened at t_open, up to t_end.
// Criterion: the earliest start t_s = t_open + j τ/2 (j = 0, 1, …) such that the rate of the first block
// [t_s, t_s + τ] agrees with the block rates of the rest of the window (blocks of τ up to t_end, at least
// 4 of them): |W_first − mean| ≤ 2 sd √(1 + 1/n_rest). It catches the transient after the opening (the
// rate rises from 0 while the flow sets up); a slow drift over the whole run widens sd and passes it, so
// the rates of the two halves of the detected window are reported as well, and `drifting` says whether
// they differ by more than twice their combined uncertainty.
struct SteadyState {
  bool found = false;
  double start = 0;          // detected start of the steady window, s
  double block = 0;          // τ, s
  FlowRateEstimate rate;     // over [start, t_end]
  FlowRateEstimate first_half, second_half;  // over the two halves of [start, t_end]
  bool drifting = false;     // |W_2 − W_1| > 2 √(σ_1² + σ_2²)
  std::string note;          // why none was found, or the criterion
};
SteadyState detect_steady_state(const std::vector<double>& t, const std::vector<double>& mass, double t_open,
                                double t_end, double block = 0.1);

}  // namespace sg
