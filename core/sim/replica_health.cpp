// Simulation's stability checks: every running replica against its own limits, in one call to the
// backend; a failing replica is stopped alone (with several) or stops the run (with one).
#include <chrono>

#include "core/sim/simulation.h"

namespace sg {

void Simulation::check_health() {
  if (!lanes_[0].health.enabled()) return;
  const double now = static_cast<double>(step_) * base().dt;
  const auto t0 = std::chrono::steady_clock::now();
  if (lanes_.size() == 1 && !stop_alone_) {
    // One replica: a failure throws InstabilityError; the backend keeps the checkpoint.
    lanes_[0].health.check(*backend_, step_, now);
    health_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return;
  }
  std::vector<HealthLimits> limits;
  std::vector<char> active;
  for (const Lane& l : lanes_) limits.push_back(l.health.limits()), active.push_back(l.failure ? 0 : 1);
  std::vector<HealthReport> reports = backend_->check_replica_health(limits, active);
  std::vector<int> failed;
  std::vector<std::uint64_t> good_step(lanes_.size());
  std::vector<double> good_time(lanes_.size());
  for (int r = 0; r < replica_count(); ++r) {
    Lane& l = lanes_[r];
    if (l.failure) continue;
    good_step[r] = l.health.last_good_step(), good_time[r] = l.health.last_good_time();
    reports[r] = l.health.judge(reports[r], step_, now);
    if (!reports[r].ok()) failed.push_back(r);
  }
  if (!failed.empty()) {
    collect_fields();  // the field sums on the backend's side so far, the failing replicas' included
    // The failing replicas' last good states from the checkpoint, in its layout (grains may have
    // been deleted since), before their grains leave the backend.
    const ParticleView kept = backend_->checkpoint_view();
    std::vector<char> keep(backend_->grain_count(), 1);
    for (int r : failed) {
      auto f = std::make_unique<ReplicaFailure>();
      f->report = reports[r];
      f->last_good_step = good_step[r], f->last_good_time = good_time[r];
      if (!checkpoint_first_.empty())
        f->last_good = copy_of(slice_of(kept, checkpoint_first_[r], checkpoint_first_[r + 1] - checkpoint_first_[r]));
      for (std::size_t i = backend_->replica_first(r); i < backend_->replica_first(r + 1); ++i) keep[i] = 0;
      lanes_[r].failure = std::move(f);
    }
    backend_->remove_grains(keep);
  }
  // Every replica still running passed: the state now is the last good one of each.
  backend_->keep_checkpoint();
  checkpoint_first_.clear();
  for (int r = 0; r <= replica_count(); ++r) checkpoint_first_.push_back(backend_->replica_first(r));
  health_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace sg
