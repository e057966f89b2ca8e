// The CPU thread count of a run that was not given one (--threads), chosen from what the machine
// gives it: on a shared machine other processes may hold some cores, and then threads that wait at
// every step's barriers for a thread the kernel has put aside make N threads slower than one. The
// tuner times the run's slices (Simulation::run) per step, and every so often, or at once when a
// slice is much slower than before, runs one slice at another count (half or double the current
// one, within [1, max]; a short slice, since the other count may be much slower) and keeps whichever was faster by a margin. The CPU backend's results are
// the same bits for any thread count, so the choice changes only the wall time.
#pragma once

#include <cstdint>
#include <map>

namespace sg {

class ThreadTuner {
 public:
  explicit ThreadTuner(int max_threads);

  // The count for the next slice, given the one just run: `steps` steps in `seconds` of wall time at
  // threads() (or the probe's count). Slices shorter than kMinSeconds (or kMinSteps) are judged together with the
  // next ones (one alone is too noisy).
  int after_slice(std::uint64_t steps, double seconds);
  int threads() const { return current_; }
  bool probing() const { return probing_ != 0; }  // the next slice is a probe (run it kProbeLength long)
  int changes() const { return changes_; }        // switches of the count so far
  int probes() const { return probes_; }

  static constexpr double kMinSeconds = 0.02;  // s
  // A probe is kept when its cost per step is below this × the current count's usual cost: fewer
  // threads by a small margin, more threads by a larger one (a hog paused for a moment can make a
  // probe with more threads look fast once).
  static constexpr double kMarginFewer = 0.9, kMarginMore = 0.8;
  static constexpr double kSlower = 1.8;          // a slice this much slower than its count's usual cost probes at once
  static constexpr double kProbeLength = 0.125;   // a probe slice's share of a usual slice's simulated time
  static constexpr std::uint64_t kMinSteps = 64;  // steps judged together at least (a rebuild is a few steps' cost)
  static constexpr int kFirstProbe = 3;           // judged slices before the first probe
  static constexpr int kProbeEvery = 12;          // judged slices between probes otherwise (doubled after each
                                                  // probe that lost, up to 8 ×, so a steady load costs little)

 private:
  int other_count() const;
  int max_ = 1, current_ = 1;
  int probing_ = 0;          // the count of the probe slice running now (0: none)
  double before_probe_ = 0;  // the current count's usual cost per step when the probe started, s
  int since_probe_ = 0;
  std::uint64_t pending_steps_ = 0;  // slices at the current plan's count not yet judged
  double pending_seconds_ = 0;
  int interval_ = kFirstProbe;
  int changes_ = 0, probes_ = 0;
  bool widen_next_ = false;      // alternate halving and doubling when both are possible
  std::map<int, double> usual_;  // each count's recent cost per step (exponential average), s
};

}  // namespace sg
