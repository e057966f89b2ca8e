// CPU backend: OpenMP over grains, structure-of-arrays state in double precision. Deterministic: every
// grain sums its own forces in a fixed order, so results are bit-identical for any thread count.
//
// It holds one or more independent replicas of a scene (the same physics; each its own grains, walls,
// neighbour list, skin and rebuild decisions), one after another in the same arrays, advanced by the
// same loops. A replica never sees another's grains (each has its own list, built over its own grains
// only), and it rebuilds exactly when and how it would alone, so replica r gives the bits of its scene
// run alone.
#pragma once

#include <memory>

#include "core/backend/backend.h"
#include "core/backend/cpu/contact_sums.h"
#include "core/backend/cpu/grain_rows.h"
#include "core/backend/grain_forces.h"
#include "core/neighbor/half_list.h"
#include "core/physics/material.h"

namespace sg {

class CpuBackend final : public Backend {
 public:
  CpuBackend(const Scene& scene, const BackendOptions& opt);
  // Replicas: one scene each (same materials, time step and physics switches; grains and walls may
  // differ). Throws std::invalid_argument naming the replica whose scene cannot share the run.
  CpuBackend(const std::vector<Scene>& replicas, const BackendOptions& opt);

  std::string name() const override { return "cpu"; }
  void advance(std::uint64_t steps) override;
  double time() const override { return time_; }
  std::size_t grain_count() const override { return state_.size(); }
  ParticleView host_view() override { return make_host_view(state_); }
  // Every replica's wall `wall` (replicas share their walls' numbering).
  void set_slot_open(int wall, bool open) override;
  void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) override;
  // Only replicas that lose grains rebuild their list (as they would alone).
  void remove_grains(const std::vector<char>& keep) override;
  BackendCounters counters() const override { return counters_; }
  // Scans each replica in place with its own Verlet list (every overlapping pair is in it), against the
  // same limits; the first failure (lowest replica, then lowest index) is reported, the sums are over
  // all replicas.
  HealthReport check_health(const HealthLimits& limits) override;
  std::vector<HealthReport> check_replica_health(const std::vector<HealthLimits>& limits,
                                                 const std::vector<char>& active) override;

  // Replica r's grains are in the order its scene alone would have them; grain ids are unique within a
  // replica.
  int replica_count() const override { return static_cast<int>(replicas_.size()); }
  std::size_t replica_first(int r) const override;

  // Checkpoints (cpu_backend_state.cpp): the arrays, lists and springs as they are, so a restored
  // backend steps on bit for bit.
  bool writes_checkpoints() const override { return true; }
  bool set_threads(int n) override {
    if (n > 0 && n != threads_) threads_ = n, blocks_stale_ = true;
    return true;
  }
  void save_state(ByteWriter& out) override;
  void restore_state(ByteReader& in, bool grains_only) override;

 private:
  // One replica's own part of the run: its slice of the arrays, walls, list and rebuild state.
  struct Replica {
    int first = 0, count = 0;  // grains [first, first + count)
    std::vector<Wall<double>> walls;
    std::vector<PairMaterial<double>> wall_pairs;  // [grain material * n_walls + wall]
    std::vector<Vec3d> wall_spring;                // tangential springs with walls, m  (count x n_walls)
    // The walls each grain can touch before the next rebuild (walls_within of its reference position,
    // reach = skin ≥ the trigger), so the force loop looks at those only. (count)
    std::vector<std::uint32_t> near_walls;
    double skin = 0;                // absolute Verlet skin, m
    double trigger = 0;             // a displacement beyond this since the last rebuild rebuilds, m
    double plane_y = 0;             // the plane of a 2D scene (every grain's y), m
    NeighborList list;              // a half list, in the replica's own numbering (half_list.h)
    GrainSlabs slabs;               // its slabs
    std::vector<ContactSums> sums;  // each grain's sums in slab order (list.row_of), cpu_forces.cpp
    GrainRows rows;                 // the grains and the list's partners in slab order (grain_rows.h)
    CellGrid grid;
    bool force_rebuild = true;
  };

  // Each step's loops run the shared per-grain routines (grain_forces.h, grain_motion.h) in the
  // variant chosen for the scene (step_variant.h), over the grains of every replica.
  GrainArrays<double> grains();
  GrainForceModel<double> force_model(const Replica& rep) const;
  // The forces of every grain into the replicas' sums; into the grains' arrays too where `store`
  // (the last evaluation of an advance: within it, the kicks read the sums).
  void compute_forces(bool store = true);
  void rebuild(int r);
  void find_near_walls(int r);  // Replica::near_walls from the reference positions and the walls now
  void kick(double half_dt);
  void kick_drift(double half_dt, int half_kicks, bool from_sums, std::vector<double>& max_d2);
  void add_replica(const Scene& scene, int first);
  // Calls f(i, rep, k, q) for the grains of thread block b (every grain i, replica rep's grain k in
  // its row q), slab by slab.
  template <class F>
  void for_grains_of_block(int b, F&& f) {
    for (int t = block_start_[b]; t < block_start_[b + 1]; ++t) {
      Replica& rep = replicas_[slab_order_[t].r];
      const int s = slab_order_[t].s;
      for (int q = rep.slabs.start[s]; q < rep.slabs.start[s + 1]; ++q) {
        const int k = rep.slabs.grains[q];
        f(rep.first + k, rep, k, q);
      }
    }
  }
  void assign_blocks();     // slab_order_ and block_start_ for the lists and thread count now
  void put_records(int r);  // replica r's GrainRows, whole, for its list now

  ParticleState state_;
  std::vector<Replica> replicas_;
  std::vector<std::int32_t> replica_of_;           // replica of each grain  (n)
  std::vector<PairMaterial<double>> grain_pairs_;  // [material_i * n_materials + material_j]
  int n_materials_ = 0;
  Vec3d gravity_{0, 0, 0};
  double dt_ = 0;
  bool clamp_normal_ = false;
  StepVariant variant_;  // the compiled variant of the loops the scene runs
  int threads_ = 1;
  // Every replica's slabs, replica after replica, cut into threads_ runs of about equal work: thread t
  // takes run t in every loop of a step (the kicks, the walls, its slabs' pairs, the stores), so that it
  // finds its grains, records and sums in its own cache from step to step, not in the other core's
  // (on a 2-core EPYC a line between cores takes about 0.2 µs). The cut moves only at rebuilds.
  struct SlabRef {
    int r, s;  // replica, slab
  };
  std::vector<SlabRef> slab_order_;
  std::vector<int> block_start_;  // run b: slab_order_[block_start_[b] … block_start_[b + 1])  (threads_ + 1)
  // The pair loop's halves: the slabs of even, then odd index (indices into slab_order_), and their
  // runs (phase_slabs_[p][phase_start_[p][b] …), cut by the pairs' work alone.
  std::vector<int> phase_slabs_[2], phase_start_[2];
  bool blocks_stale_ = true;  // a list or the thread count changed since assign_blocks()
  double time_ = 0;

  std::vector<double> x_ref_, y_ref_, z_ref_;  // positions at the last rebuild of their replica, m  (n each)
  std::vector<std::uint8_t> reset_;            // grains whose history must not be carried (teleported)  (n)
  BackendCounters counters_;
  // Each thread's pairs and wall contacts between gathering and summing (cpu_forces.cpp). Defined
  // where the force loop is, since their lanes are as wide as that file's instruction set allows
  // (SANDGLASS_NATIVE), which other files that include this one need not share.
  struct ForceScratch;
  std::unique_ptr<ForceScratch, void (*)(ForceScratch*)> scratch_{nullptr, nullptr};
};

}  // namespace sg
