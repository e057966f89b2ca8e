// The CPU thread count of a run that was not given one (--threads), chosen from what the machine
// gives it: on a shared machine other processes may hold some cores, and then threads that wait at
// every step's barriers for a thread the kernel has put aside make N threads slower than one. The
// tuner times the run's slices (Simulation::run) per step, and every so often, or at once when a
// slice is much slower than before, runs another count (half or double the current one, within
// [1, max]) on short slices until it can judge it, and keeps whichever was faster by a margin. The CPU
// backend's results are the same bits for any thread count, so the choice changes only the wall time.
#pragma once

#include <cstdint>
#include <map>

namespace sg {

class ThreadTuner {
 public:
  explicit ThreadTuner(int max_threads);

  // The count for the next slice, given the one just run: `steps` steps in `seconds` of wall time at
  // threads() (or the probe's count). Slices shorter than kMinSeconds (or kMinSteps) are judged together with the
  // next ones (one alone is too noisy), unless they took kLongSeconds.
  int after_slice(std::uint64_t steps, double seconds);
  int threads() const { return current_; }
  bool probing() const { return probing_ != 0; }  // the next slice is a probe (run it kShortSliceSteps long)
  int changes() const { return changes_; }        // switches of the count so far
  int probes() const { return probes_; }

  static constexpr double kMinSeconds = 0.02;  // s
  static constexpr double kLongSeconds = 0.1;  // s: slices this long are judged however few their steps
  // A tuned run's first slice and each probe slice, steps (Simulation::run): short, since the other
  // count may be many times slower; a probe runs such slices until they are judged.
  static constexpr int kShortSliceSteps = 8;
  // A probe is kept when its cost per step is below this × the current count's usual cost: fewer
  // threads by a small margin, more threads by a larger one (a hog paused for a moment can make a
  // probe with more threads look fast once).
  static constexpr double kMarginFewer = 0.9, kMarginMore = 0.8;
  static constexpr double kSlower = 1.8;          // a slice this much slower than its count's usual cost probes at once
  static constexpr std::uint64_t kMinSteps = 64;  // steps judged together at least (a rebuild is a few steps' cost)
  // Judged slices before the first probe: one, since a run that starts beside busy cores loses most
  // of its time before the first probe (measured on 2 cores, two threads beside two hogs: 64 steps of
  // a 500-grain hopper took 2.8 s, 43 ms a step, where one thread takes 1.2 s for the whole run).
  static constexpr int kFirstProbe = 1;
  static constexpr int kProbeEvery = 12;  // judged slices between probes otherwise (doubled after each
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
