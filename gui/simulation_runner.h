// The simulation side of the front end: owns the Simulation, takes the commands the panels (or a
// script) queued, applies them between steps and advances the run a few steps per drawn frame, so that
// the window stays responsive (the run is interleaved with drawing on one thread; the view reads the
// state only between frames). No OpenGL here: tested on its own.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "core/scene/scene.h"
#include "core/sim/simulation.h"
#include "gui/command_queue.h"

namespace sg::gui {

// [SECTION] commands
struct Play {};                        // advance steps_per_frame steps every frame
struct Pause {};                       // stop advancing (queued steps are dropped)
struct RunSteps { std::uint64_t steps = 1; };  // advance this many steps (over several frames), then pause
struct Reset {};                       // start the current scene again from t = 0
struct SetStepsPerFrame { int steps = 10; };   // 1 … kMaxStepsPerFrame
struct SetOutletOpen { bool open = true; };    // hoppers and silos
struct SetRecycling { bool recycle = true; };  // off: discharged grains are deleted
struct Restart { Scene scene; };       // a new scene (the scene panel's edits), from t = 0

using SimCommand = std::variant<Play, Pause, RunSteps, Reset, SetStepsPerFrame, SetOutletOpen, SetRecycling, Restart>;

constexpr int kMaxStepsPerFrame = 100000;

// [SECTION] runner
class SimulationRunner {
 public:
  SimulationRunner(Scene scene, std::string backend_kind, BackendOptions options);

  // Queue a command; it takes effect at the start of the next advance_frame().
  void push(SimCommand command) { queue_.push(std::move(command)); }

  // Applies every queued command in order, then advances by steps_per_frame() steps when playing, or by
  // up to steps_per_frame() of the steps still owed to RunSteps. Returns the steps advanced. An
  // unstable run is paused and its message kept in last_error(); the state is then that of the failure.
  std::uint64_t advance_frame();

  Simulation& simulation() { return *sim_; }
  const Simulation& simulation() const { return *sim_; }
  const Scene& scene() const { return scene_; }  // the scene the simulation started from
  bool playing() const { return playing_; }
  bool busy() const { return playing_ || owed_steps_ > 0; }  // steps will be taken next frame
  int steps_per_frame() const { return steps_per_frame_; }
  std::uint64_t owed_steps() const { return owed_steps_; }
  // Bumped whenever the simulation is made again (reset, restart): views drop what they derived.
  int generation() const { return generation_; }
  const std::string& last_error() const { return last_error_; }
  double time() const { return double(sim_->steps()) * sim_->scene().dt; }  // s

 private:
  void apply(const SimCommand& command);
  void restart(const Scene& scene);

  Scene scene_;
  std::string backend_kind_;
  BackendOptions options_;
  std::unique_ptr<Simulation> sim_;
  CommandQueue<SimCommand> queue_;
  bool playing_ = false;
  int steps_per_frame_ = 10;
  std::uint64_t owed_steps_ = 0;
  int generation_ = 0;
  std::string last_error_;
};

}  // namespace sg::gui
