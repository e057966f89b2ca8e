// The simulation driver: owns a backend, applies the scene's events between steps (outlet opening,
// discharge with recycling or deletion, time-series samples, snapshots) and keeps the run's records.
// The Scene it holds is const: what the interactive front end switches while the run goes on (outlet,
// recycling) is the Simulation's own run state (RunSwitches).
//
// A run may hold several replicas (independent copies of a scene, core/scene/replicas.h) in one
// backend: each has its own scene, random draws, discharge, records, statistics and stability check,
// and replica r gives what its scene would alone. An unstable replica is stopped alone (its grains
// leave the backend, its last good state is kept here) while the others go on.
#pragma once

#include <atomic>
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
#include "core/sim/thread_tuner.h"
#include "core/stats/fields.h"

namespace sg {

class ByteWriter;
class ByteReader;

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

// A replica stopped by a failed stability check.
struct ReplicaFailure {
  HealthReport report;  // the failed check
  std::uint64_t last_good_step = 0;
  double last_good_time = 0;  // s
  ParticleState last_good;    // its grains at the last passing check
};

class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend_kind, const BackendOptions& opt);
  // One replica per scene; they must share materials, time step, end time and physics switches
  // (std::invalid_argument names the first that does not).
  Simulation(const std::vector<Scene>& replicas, const std::string& backend_kind, const BackendOptions& opt);

  // Advance to simulated time `t` (rounded to whole steps), applying every event on the way. Every
  // stability.check_every the state is checked. With one replica a violation throws InstabilityError
  // (the backend's checkpoint_view() then holds the state of the last passing check); with several,
  // the replica is stopped (failure(r)) and the others go on. Returns early once every replica stopped.
  void run_until(double t);
  // run_until(end), calling `progress` about every `report_seconds` of wall time. `at_slice_end`, when
  // given, is called before the first slice and after each: it returns the simulated time (s) at which
  // a slice is to end next (a checkpoint due then), and the run stops there between steps. Where the
  // slices end does not change the run's bits.
  void run(double end, const std::function<void(const Progress&)>& progress, double report_seconds = 0.5,
           const std::function<double()>& at_slice_end = {});

  // Add a time-series row for the current step unless the last row is of it (run() does this).
  void finish();

  Backend& backend() { return *backend_; }
  // The thread tuner of a CPU run given no thread count (BackendOptions::tune_threads), else null.
  const ThreadTuner* thread_tuner() const { return tuner_.get(); }
  int replica_count() const { return static_cast<int>(lanes_.size()); }
  // Replica r's scene as given, with dt resolved to the step in use (time_step().dt); constant for the
  // life of the Simulation: commands change the run state, not the scene.
  const Scene& scene(int r = 0) const { return lanes_.at(r).scene; }
  const TimeStepReport& time_step() const { return time_step_; }
  const std::vector<TimeSeriesRow>& timeseries(int r = 0) const { return lanes_.at(r).series; }
  double outlet_open_time() const { return open_time_; }  // s, < 0 if the outlet never opened
  std::uint64_t steps() const { return step_; }
  double particle_steps() const { return particle_steps_; }  // Σ grains over steps (all replicas)
  double step_seconds() const { return step_seconds_; }      // wall time inside the backend, s
  std::int64_t initial_grains(int r = 0) const { return lanes_.at(r).initial_grains; }
  // Called with the whole backend's view (every replica; replica_slice() cuts one out), in the order added.
  void add_snapshot_hook(SnapshotHook hook) { snapshot_hooks_.push_back(std::move(hook)); }
  // Time-averaged fields over the steady window (null when the scene has no statistics); complete
  // after finish() (a GPU backend keeps its sums on the device until then).
  const FieldAccumulator* fields(int r = 0) const { return lanes_.at(r).fields.get(); }
  const HealthMonitor& health(int r = 0) const { return lanes_.at(r).health; }
  double health_seconds() const { return health_seconds_; }  // wall time of every stability check, s
  double discharge_seconds() const {
    return discharge_seconds_;
  }                                                          // wall time counting and recycling discharged grains, s
  double sample_seconds() const { return sample_seconds_; }  // wall time of time-series rows and field snapshots, s
  // Replica r's grains now, or its last good state once stopped.
  ParticleView replica_view(int r);
  // Replica r's grains within a view of the whole backend (the snapshot hook's).
  ParticleView replica_slice(const ParticleView& all, int r) const;
  // Set when replica r was stopped by a failed check (null while it runs).
  const ReplicaFailure* failure(int r) const { return lanes_.at(r).failure.get(); }
  bool all_stopped() const;
  // From now on a failed check stops the failing replica alone even when it is the only one (failure(0),
  // no InstabilityError): a study's MPI rank may hold one replica of many.
  void stop_replicas_alone() { stop_alone_ = true; }

  // From now on run_until() and run() return at the next event (whole steps only) once `*flag` is set,
  // without run()'s finish(): a signal handler sets it (apps/sandglass/interrupts.h). Null: never.
  void watch_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }
  bool stop_requested() const { return stop_flag_ && stop_flag_->load(std::memory_order_relaxed); }

  // Checkpoints (simulation_state.cpp). save_state() writes the whole run: the backend's state, the
  // clock, the outlet and recycling switches, and each replica's random draws, discharge counts, time
  // series, field sums, stability budget and failure. A Simulation made again from the same scenes and
  // options continues bit for bit after restore_state(), which throws std::runtime_error naming what
  // does not fit.
  void save_state(ByteWriter& out);
  void restore_state(ByteReader& in);
  // A new run from saved state ("fill once, discharge many"): the grains of `in` with their springs,
  // at its time, in this Simulation's walls (another outlet width); its records, discharge counts,
  // stability budget and random draws start afresh from there, and an outlet due open by now opens.
  // Needs as many replicas as the saved run.
  void continue_from(ByteReader& in);

  // Commands of the interactive front end, applied between steps. Opening or closing the outlet by
  // hand overrides the scene's settle_time (the outlet then stays as set); the flow-rate window starts
  // at the first opening. Closing it during a discharge cuts the stream like a knife gate: the grains
  // that overlap the gate leave as discharged grains (recycled when recycling is on) rather than be
  // pushed out of it. Recycling off deletes discharged grains instead (hoppers and silos only); the
  // scene's hopper.discharge is only where the run starts from.
  void set_outlet_open(bool open);
  bool outlet_open() const { return switches_.outlet_open; }
  void set_recycling(bool recycle);
  bool recycling() const { return switches_.recycling; }

  // Grains counted as in the hopper for `v` (centre above z = 0 for hoppers; all otherwise).
  std::int64_t grains_in_hopper(const ParticleView& v) const;

 private:
  // One replica's part of the run.
  struct Lane {
    explicit Lane(const Scene& s);
    Scene scene;  // with dt = time_step_.dt
    std::mt19937_64 rng;
    std::int64_t initial_grains = 0, discharged_grains = 0;
    double discharged_mass = 0;  // kg
    std::vector<TimeSeriesRow> series;
    std::unique_ptr<FieldAccumulator> fields;
    HealthMonitor health;
    std::unique_ptr<ReplicaFailure> failure;
  };

  std::uint64_t steps_for(double t) const;
  void handle_discharge();
  // Counts the grains of `gone` for which leaves(replica, centre, radius) holds as discharged by their
  // replicas and recycles them to the top of its fill, or removes them.
  void discharge(const GrainSelection& gone, const std::function<bool(int, const Vec3d&, double)>& leaves);
  void close_through_the_stream();  // set_outlet_open(false) during a discharge
  void open_outlet_by_itself();     // at the scene's settle time (open_step), now
  void sample();
  void sample_fields();   // one field snapshot, on the backend's side when it can
  void collect_fields();  // move the backend's field sums into the fields
  void check_health();    // every running replica; stops (or, with one, throws for) a failing one
                          // (replica_health.cpp)

  // What commands between steps switch; starts from the scene's settings.
  struct RunSwitches {
    bool recycling = false;  // discharged grains go back in at the top (hoppers and silos); else deleted
    bool outlet_open = false;
    std::uint64_t open_step = 0;  // step at which the outlet opens by itself (UINT64_MAX after a command)
  };

  // What every replica shares (time step, end time, events, cadences): replica 0's scene.
  const Scene& base() const { return lanes_[0].scene; }

  TimeStepReport time_step_;
  std::vector<Lane> lanes_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<ThreadTuner> tuner_;
  std::vector<SnapshotHook> snapshot_hooks_;
  std::vector<std::size_t> checkpoint_first_;  // replica_first of every replica when the checkpoint was kept

  RunSwitches switches_;
  std::uint64_t step_ = 0;
  double open_time_ = -1;
  std::uint64_t sample_every_ = 1, snapshot_every_ = 0, check_every_ = 1;  // in steps
  double particle_steps_ = 0;
  double step_seconds_ = 0;
  double health_seconds_ = 0;
  double discharge_seconds_ = 0;
  double sample_seconds_ = 0;
  bool stop_alone_ = false;
  const std::atomic<bool>* stop_flag_ = nullptr;
  std::uint64_t fields_every_ = 0;  // steps between field snapshots (0: none)
  std::uint64_t health_every_ = 0;  // steps between stability checks (0: none)
};

// The statistics grid of a hopper or silo scene: across the whole width (x) or radius (r), from the
// removal plane to statistics.height (default min(H, 10 D0)), cells of statistics.cell_size diameters.
FieldGrid statistics_grid(const Scene& scene);

}  // namespace sg
