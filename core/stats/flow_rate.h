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

}  // namespace sg
