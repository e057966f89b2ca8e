#include "core/sim/thread_tuner.h"

#include <algorithm>

namespace sg {

ThreadTuner::ThreadTuner(int max_threads) : max_(std::max(1, max_threads)), current_(max_) {}

int ThreadTuner::other_count() const {
  const int fewer = std::max(1, current_ / 2), more = std::min(max_, current_ * 2);
  if (fewer == current_) return more;
  if (more == current_) return fewer;
  return widen_next_ ? more : fewer;
}

int ThreadTuner::after_slice(std::uint64_t steps, double seconds) {
  if (max_ == 1) return current_;
  // Slices too short to judge add up with the next ones at the same count.
  pending_steps_ += steps, pending_seconds_ += seconds;
  // Enough steps, or a few that took long enough to measure (a start beside busy cores: 40 ms a step).
  const bool judged = (pending_steps_ >= kMinSteps && pending_seconds_ >= kMinSeconds) ||
                      pending_seconds_ >= kLongSeconds;
  if (!judged) return probing_ ? probing_ : current_;
  const double cost = pending_seconds_ / static_cast<double>(pending_steps_);
  pending_steps_ = 0, pending_seconds_ = 0;
  if (probing_) {
    // The probe slice is done: keep its count if it was clearly faster than the current one usually is.
    const int tried = probing_;
    probing_ = 0;
    usual_[tried] = cost;
    if (cost < (tried < current_ ? kMarginFewer : kMarginMore) * before_probe_) {
      current_ = tried, ++changes_;
      widen_next_ = false;
      interval_ = kProbeEvery;
    } else {
      widen_next_ = !widen_next_;
      interval_ = std::min(8 * kProbeEvery, std::max(kProbeEvery, 2 * interval_));
    }
    since_probe_ = 0;
    return current_;
  }
  const auto usual = usual_.find(current_);
  const bool much_slower = usual != usual_.end() && cost > kSlower * usual->second;
  usual_[current_] = usual == usual_.end() || much_slower ? cost : 0.7 * usual->second + 0.3 * cost;
  if (much_slower) interval_ = kProbeEvery;
  if (much_slower || ++since_probe_ >= interval_) {
    probing_ = other_count();
    before_probe_ = usual_[current_];
    ++probes_;
    return probing_;
  }
  return current_;
}

}  // namespace sg
