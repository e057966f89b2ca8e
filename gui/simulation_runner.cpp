#include "gui/simulation_runner.h"

#include <algorithm>
#include <stdexcept>

#include "core/sim/health_monitor.h"

namespace sg::gui {

SimulationRunner::SimulationRunner(Scene scene, std::string backend_kind, BackendOptions options)
    : scene_(std::move(scene)), backend_kind_(std::move(backend_kind)), options_(options) {
  restart(scene_);
}

void SimulationRunner::restart(const Scene& scene) {
  auto fresh = std::make_unique<Simulation>(scene, backend_kind_, options_);  // may throw: keep the old one
  sim_ = std::move(fresh);
  scene_ = scene;
  owed_steps_ = 0;
  last_error_.clear();
  ++generation_;
}

void SimulationRunner::apply(const SimCommand& command) {
  std::visit(
      [this](const auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, Play>) {
          playing_ = true;
        } else if constexpr (std::is_same_v<C, Pause>) {
          playing_ = false;
          owed_steps_ = 0;
        } else if constexpr (std::is_same_v<C, RunSteps>) {
          playing_ = false;
          owed_steps_ += c.steps;
        } else if constexpr (std::is_same_v<C, Reset>) {
          restart(scene_);
        } else if constexpr (std::is_same_v<C, SetStepsPerFrame>) {
          if (c.steps < 1 || c.steps > kMaxStepsPerFrame)
            throw std::invalid_argument("steps per frame = " + std::to_string(c.steps) + ": must be in [1, " +
                                        std::to_string(kMaxStepsPerFrame) + "]");
          steps_per_frame_ = c.steps;
        } else if constexpr (std::is_same_v<C, SetOutletOpen>) {
          if (sim_->scene().outlet_wall < 0) throw std::invalid_argument("this scene has no outlet to open or close");
          sim_->set_outlet_open(c.open);
        } else if constexpr (std::is_same_v<C, SetRecycling>) {
          if (!sim_->scene().hopper) throw std::invalid_argument("recycling needs a hopper or silo scene");
          sim_->set_recycling(c.recycle);
        } else if constexpr (std::is_same_v<C, Restart>) {
          restart(c.scene);
        }
      },
      command);
}

std::uint64_t SimulationRunner::advance_frame() {
  for (const SimCommand& c : queue_.take_all()) {
    try {
      apply(c);
    } catch (const std::exception& e) {
      last_error_ = e.what();  // a refused command leaves the run as it was
    }
  }
  std::uint64_t steps = 0;
  if (playing_) {
    steps = std::uint64_t(steps_per_frame_);
  } else if (owed_steps_ > 0) {
    steps = std::min<std::uint64_t>(owed_steps_, std::uint64_t(steps_per_frame_));
    owed_steps_ -= steps;
  }
  if (steps == 0) return 0;
  const std::uint64_t before = sim_->steps();
  try {
    // run_until rounds to whole steps: (n + k)·dt / dt is n + k.
    sim_->run_until(double(before + steps) * sim_->scene().dt);
  } catch (const InstabilityError& e) {
    playing_ = false;
    owed_steps_ = 0;
    last_error_ = std::string("unstable run stopped at ") + e.what();
  }
  return sim_->steps() - before;
}

}  // namespace sg::gui
