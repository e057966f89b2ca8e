// The simulation driver: owns a backend, applies the scene's events between steps (outlet opening,
// discharge with recycling or deletion, time-series samples, snapshots) and keeps the run's records.
// The Scene it holds is const: what the interactive front end switches while the run goes on (outlet,
// recycling) is the Simulation's own run state (RunSwitches).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"
#include "core/scene/time_step.h"
#include "core/sim/health_monitor.h"
#include "core/stats/fields.h"

namespace sg {

struct TimeSeriesRow {
  double time = 0;                     // s
  std::int64_t grains_in_hopper = 0;   // grains with centre above the bottom (all grains if no hopper)
  std::int64_t discharged_grains = 0;  // cumulative
  double discharged_mass = 0;          // cumulative, kg
  double kinetic_translational = 0;    // J
  double kinetic_rotational = 0;       // J
  double mean_contacts = 0;            // contacts per grain (grains and walls)
};

struct Progress {
  double time = 0, end_time = 0;  // s
  std::uint64_t steps = 0;
  double steps_per_second = 0;  // over the last report interval
  std::int64_t grains_in_hopper = 0;
  double eta_seconds = 0;
};

// Called for each snapshot due (time, view); the run writer uses it for VTK files.
using SnapshotHook = std::function<void(double, const ParticleView&)>;

class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend_kind, const BackendOptions& opt);

  // Advance to simulated time `t` (rounded to whole steps), applying every event on the way. Every
  // stability.check_every the state is checked; a violation throws InstabilityError (the backend's
  // checkpoint_view() then holds the state of the last passing check).
  void run_until(double t);
  // run_until(end), calling `progress` about every `report_seconds` of wall time.
  void run(double end, const std::function<void(const Progress&)>& progress, double report_seconds = 0.5);

  // Add a time-series row for the current step unless the last row is of it (run() does this).
  void finish();

  Backend& backend() { return *backend_; }
  // The scene as given, with dt resolved to the step in use (time_step().dt); constant for the life of
  // the Simulation: commands change the run state, not the scene.
  const Scene& scene() const { return scene_; }
  const TimeStepReport& time_step() const { return time_step_; }
  const std::vector<TimeSeriesRow>& timeseries() const { return series_; }
  double outlet_open_time() const { return open_time_; }  // s, < 0 if the outlet never opened
  std::uint64_t steps() const { return step_; }
  double particle_steps() const { return particle_steps_; }  // Σ grains over steps
  double step_seconds() const { return step_seconds_; }      // wall time inside the backend, s
  std::int64_t initial_grains() const { return initial_grains_; }
  void set_snapshot_hook(SnapshotHook hook) { snapshot_hook_ = std::move(hook); }
  // Time-averaged fields over the steady window (null when the scene has no statistics); complete
  // after finish() (a GPU backend keeps its sums on the device until then).
  const FieldAccumulator* fields() const { return fields_.get(); }
  const HealthMonitor& health() const { return health_; }

  // Commands of the interactive front end, applied between steps. Opening or closing the outlet by
  // hand overrides the scene's settle_time (the outlet then stays as set); the flow-rate window starts
  // at the first opening. Recycling off deletes discharged grains instead (hoppers and silos only);
  // the scene's hopper.discharge is only where the run starts from.
  void set_outlet_open(bool open);
  bool outlet_open() const { return switches_.outlet_open; }
  void set_recycling(bool recycle);
  bool recycling() const { return switches_.recycling; }

  // Grains counted as in the hopper for `v` (centre above z = 0 for hoppers; all otherwise).
  std::int64_t grains_in_hopper(const ParticleView& v) const;

 private:
  std::uint64_t steps_for(double t) const;
  void handle_discharge();
  void sample();
  void sample_fields();   // one field snapshot, on the backend's side when it can
  void collect_fields();  // move the backend's field sums into fields_

  // What commands between steps switch; starts from the scene's settings.
  struct RunSwitches {
    bool recycling = false;  // discharged grains go back in at the top (hoppers and silos); else deleted
    bool outlet_open = false;
    std::uint64_t open_step = 0;  // step at which the outlet opens by itself (UINT64_MAX after a command)
  };

  TimeStepReport time_step_;
  const Scene scene_;  // with dt = time_step_.dt
  std::unique_ptr<Backend> backend_;
  std::mt19937_64 rng_;
  SnapshotHook snapshot_hook_;

  RunSwitches switches_;
  std::uint64_t step_ = 0;
  double open_time_ = -1;
  std::uint64_t sample_every_ = 1, snapshot_every_ = 0, check_every_ = 1;  // in steps
  std::int64_t discharged_grains_ = 0;
  double discharged_mass_ = 0;
  double particle_steps_ = 0;
  double step_seconds_ = 0;
  std::int64_t initial_grains_ = 0;
  std::vector<TimeSeriesRow> series_;
  std::unique_ptr<FieldAccumulator> fields_;
  std::uint64_t fields_every_ = 0;  // steps between field snapshots (0: none)
  HealthMonitor health_;
  std::uint64_t health_every_ = 0;  // steps between stability checks (0: none)
};

// The statistics grid of a hopper or silo scene: across the whole width (x) or radius (r), from the
// removal plane to statistics.height (default min(H, 10 D0)), cells of statistics.cell_size diameters.
FieldGrid statistics_grid(const Scene& scene);

}  // namespace sg
