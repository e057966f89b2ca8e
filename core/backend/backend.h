// The interface every backend (CPU, CUDA) implements. A backend owns the particle state and the
// contact history; the simulation driver and the output writers see a read-only ParticleView, and
// change the state only through the commands below, between steps.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/backend/health.h"
#include "core/backend/step_variant.h"
#include "core/scene/scene.h"
#include "core/state/grain_instance.h"
#include "core/stats/grain_sample.h"
#include "core/state/particle_state.h"

namespace sg {

class ByteWriter;
class ByteReader;

struct BackendOptions {
  int threads = 0;        // CPU threads (0: OpenMP's default)
  std::string precision;  // CUDA backend: "float" (default) or "double"; the CPU backend is always double
  // Use the loops (CPU) or kernels (CUDA) specialised for what the scene needs: frictionless (no
  // springs, no spin), rotation off (no spin), 2D (no y, v_y, ω_x, ω_z). Off only to test and time them
  // against the general one; rotation off is honoured either way.
  bool specialise = true;
  // CUDA: run the steps between events inside one CUDA graph launch (no host round trip per step).
  // Off (or SANDGLASS_CUDA_GRAPH=0): one 4-byte read back per step decides the rebuild; the same
  // kernels in the same order, so both give the same bits (tested).
  bool cuda_graph = true;
  // Tests only (CUDA): start the neighbour list with one entry per grain and grow it, on overflow, to
  // exactly the count that overflowed, with no headroom, so that later rebuilds overflow again and
  // exercise the recovery inside the graph.
  bool tight_list = false;
  // CUDA: the device to run on, modulo the device count (a study's MPI ranks pass their rank on the
  // host, so that K ranks share the host's GPUs round robin); -1: the CUDA runtime's current device.
  int cuda_device = -1;
  // CPU: Simulation::run may change the thread count between slices (core/sim/thread_tuner.h).
  bool tune_threads = false;
};

// Counters since the backend was made.
struct BackendCounters {
  std::uint64_t steps = 0;
  std::uint64_t neighbor_rebuilds = 0;
  std::uint64_t list_growths = 0;    // CUDA: neighbour-list capacity grown after an overflow
  std::uint64_t graph_captures = 0;  // CUDA: step graphs captured (again after each buffer reallocation)
  std::uint64_t host_copies =
      0;  // CUDA: downloads of the whole state by host_view (the first after each change of the state)
};

// Sums over all grains for a time-series row.
struct StateTotals {
  double kinetic_translational = 0;  // Σ ½ m v², J
  double kinetic_rotational = 0;     // Σ ½ I ω², J (I = 2/5 m r²)
  double contacts = 0;               // Σ contacts (grains + walls)
  std::int64_t above = 0;            // grains whose centre is above the level asked for
};

// Some grains' state, selected on the backend's side (backend order).
struct GrainSelection {
  std::vector<std::size_t> index;
  std::vector<Vec3d> centre, velocity, spin;  // m, m/s, rad/s
  std::vector<double> radius, mass;           // m, kg
  std::size_t size() const { return index.size(); }
};

// The grains near the top of the fill (recycling places grains among them): every grain whose top
// (z + r) reaches above a level.
struct TopLayer {
  std::vector<std::size_t> index;  // backend order
  std::vector<Vec3d> centre;       // m
  std::vector<double> radius;      // m
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;

  // Advance by `steps` velocity-Verlet steps of the scene's dt.
  virtual void advance(std::uint64_t steps) = 0;
  // Simulated time, s.
  virtual double time() const = 0;
  // Grains in the simulation now.
  virtual std::size_t grain_count() const = 0;

  // Read-only state in host memory (the CUDA backend copies it down first; do this only for output).
  virtual ParticleView host_view() = 0;
  // Read-only state where the backend keeps it, with no copy (particle_state.h): the default is the host
  // view (the CPU backend's own arrays); the CUDA backend returns its device arrays, in its precision.
  virtual ResidentView resident_view() { return resident_view_of(host_view()); }

  // Commands, applied between steps.
  virtual void set_slot_open(int wall, bool open) = 0;
  // Move grains (by index) to new positions at rest; their contact history is dropped.
  virtual void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) = 0;
  // Remove the grains whose keep flag is 0.
  virtual void remove_grains(const std::vector<char>& keep) = 0;

  virtual BackendCounters counters() const = 0;

  // Replicas: independent copies of a scene advanced together (make_backend with several scenes).
  // Replica r holds grains [replica_first(r), replica_first(r + 1)) of every view and of the indices
  // the commands and selections use; replica_first(replica_count()) is grain_count(). One by default.
  virtual int replica_count() const { return 1; }
  virtual std::size_t replica_first(int r) const { return r <= 0 ? 0 : grain_count(); }
  // totals() of each replica, `z_level[r]` its level. The default: totals() for one replica, else the
  // host view's slices.
  virtual std::vector<StateTotals> replica_totals(const std::vector<double>& z_level);
  // check_health() of each replica against its own limits; replicas whose `active` flag is 0 are not
  // checked (their report is healthy and empty). The default: check_health() for one replica, else
  // the host view's slices, each with a list built for it.
  virtual std::vector<HealthReport> check_replica_health(const std::vector<HealthLimits>& limits,
                                                         const std::vector<char>& active);

  // Grains whose centre is below z, with their state. The default reads the host view; the CUDA
  // backend finds them on the device and copies only those.
  virtual GrainSelection grains_below(double z);
  // Totals for a time-series row; `above` counts centres above z_level. The CUDA backend reduces on
  // the device (deterministically) and copies five numbers.
  virtual StateTotals totals(double z_level);
  // The grains whose top z + r is at or above `level` (m). The CUDA backend selects them on the device
  // and copies only those.
  virtual TopLayer top_layer(double level);

  // Field sampling on the backend's side, for backends that can keep the sums where the grains are
  // (CUDA: on the device, so a sample copies nothing to the host). `grids`: one per replica, replica r's
  // grains sampled on grids[r]. Adds one snapshot to the backend's sums and returns true, or returns
  // false when this backend has no such path (the caller then samples host_view()). Sums are in
  // grain_sample.h's layout, one free-fall count per ε.
  virtual bool sample_fields(const std::vector<FieldGridParams>& grids, Vec3d gravity,
                             const std::vector<double>& epsilons);
  bool sample_fields(const FieldGridParams& grid, Vec3d gravity, const std::vector<double>& epsilons) {
    return sample_fields(std::vector<FieldGridParams>{grid}, gravity, epsilons);
  }
  // Move the sums gathered by sample_fields (replica 0's cells, then replica 1's ..., each cell
  // kFieldSumsFixed + ε count values) into `sums` and the snapshot count into `snapshots`, and zero
  // them; false when there are none.
  virtual bool take_field_sums(std::vector<double>& sums, double& snapshots);

  // Write grain_count() render records into `dst`, which lives in `space` (host memory, or device
  // memory such as a CUDA-mapped OpenGL buffer). gravity is the scene's, m/s². The default packs the
  // host view; the CUDA backend packs on the device, so Device costs no host copy. Backends that
  // cannot write device memory throw std::runtime_error for MemorySpace::Device.
  virtual void pack_instances(GrainInstance* dst, MemorySpace space, Vec3d gravity);

  // Stability check of the current state: every check of core/physics/stability.h over every grain
  // (its neighbours and the walls in `limits`), and the energy sums of the report. Runs between steps
  // at the driver's cadence, so it must cost far less than a step. The default scans the host view
  // with a neighbour list built for it; the CPU backend reuses its own list, the CUDA backend runs
  // it on the device and copies back only the report.
  virtual HealthReport check_health(const HealthLimits& limits);
  // Keep the current state as the last good one (after a passing check). The default copies the host
  // view; the CUDA backend keeps a device-side copy, so that no host copy is made per check.
  virtual void keep_checkpoint();
  // The state kept by the last keep_checkpoint(), in host memory (count 0 if none was kept).
  virtual ParticleView checkpoint_view();

  // Checkpoints of a run (core/sim/checkpoint.h). save_state() writes all that the next steps depend on:
  // grains, tangential springs (with grains and walls), neighbour lists with their reference positions
  // and rebuild flags, open slots, the clock, the counters and the stability check's last good state,
  // so that a backend made again from the same scenes and options continues bit for bit after
  // restore_state(). With `grains_only` the walls and the last good state stay this backend's own (a
  // new run continues a saved fill with other walls: a wider outlet). restore_state() throws
  // std::runtime_error when the bytes do not fit (another backend, replica count or wall count). The
  // default of both throws: the backend writes no checkpoints.
  virtual bool writes_checkpoints() const { return false; }
  // CPU threads of the next steps (a backend whose results do not depend on it may change it between
  // steps); false where the backend has no such count.
  virtual bool set_threads(int) { return false; }
  virtual void save_state(ByteWriter& out);
  virtual void restore_state(ByteReader& in, bool grains_only);

  // Seconds of device time spent in advance() so far, measured with CUDA events (−1: not a GPU).
  virtual double device_seconds() const { return -1.0; }
  // Time per phase of the step, when the backend measures it (CUDA with SANDGLASS_PROFILE=1).
  virtual std::vector<std::pair<std::string, double>> phase_seconds() const { return {}; }

 protected:
  ParticleState checkpoint_;  // the default keep_checkpoint()'s copy
};

// "cpu", "cuda" or "auto" (CUDA when built with it and a GPU is present, else CPU). Throws
// std::runtime_error with the reason when the kind cannot be made.
std::unique_ptr<Backend> make_backend(const std::string& kind, const Scene& scene, const BackendOptions& opt);
// A backend holding one replica per scene (the scenes share materials, time step and physics; their
// grains and walls may differ).
std::unique_ptr<Backend> make_backend(const std::string& kind, const std::vector<Scene>& replicas,
                                      const BackendOptions& opt);

// Whether this build has the CUDA backend and a usable GPU (with the reason when not).
bool cuda_available(std::string* reason);

// What a backend of this kind runs on: the GPU's name, or the CPU model and core count.
std::string compute_device_description(const Backend& b);

}  // namespace sg
