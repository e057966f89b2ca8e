// CPU backend: OpenMP over grains, structure-of-arrays state in double precision. Deterministic: every
// grain sums its own forces in a fixed order, so results are bit-identical for any thread count.
#pragma once

#include "core/backend/backend.h"
#include "core/backend/grain_forces.h"
#include "core/neighbor/neighbor_list.h"
#include "core/physics/material.h"

namespace sg {

class CpuBackend final : public Backend {
 public:
  CpuBackend(const Scene& scene, const BackendOptions& opt);

  std::string name() const override { return "cpu"; }
  void advance(std::uint64_t steps) override;
  double time() const override { return time_; }
  std::size_t grain_count() const override { return state_.size(); }
  ParticleView host_view() override { return make_host_view(state_); }
  void set_slot_open(int wall, bool open) override;
  void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) override;
  void remove_grains(const std::vector<char>& keep) override;
  BackendCounters counters() const override { return counters_; }
  // Scans the state in place with the backend's own Verlet list (every overlapping pair is in it).
  HealthReport check_health(const HealthLimits& limits) override {
    return scan_health(host_view(), list_, limits, threads_);
  }

 private:
  // Each step's loops run the shared per-grain routines (grain_forces.h, grain_motion.h) in the
  // variant chosen for the scene (step_variant.h).
  GrainArrays<double> grains();
  GrainForceModel<double> force_model() const;
  void compute_forces();
  void rebuild();
  void kick(double half_dt);
  double drift_and_max_displacement2();

  ParticleState state_;
  std::vector<Wall<double>> walls_;
  std::vector<PairMaterial<double>> grain_pairs_;  // [material_i * n_materials + material_j]
  std::vector<PairMaterial<double>> wall_pairs_;   // [grain material * n_walls + wall]
  int n_materials_ = 0;
  Vec3d gravity_{0, 0, 0};
  double dt_ = 0;
  double skin_ = 0;     // absolute Verlet skin, m
  double trigger_ = 0;  // a displacement beyond this since the last rebuild rebuilds, m
  bool clamp_normal_ = false;
  StepVariant variant_;  // the compiled variant of the loops the scene runs
  double plane_y_ = 0;   // the plane of a 2D scene (every grain's y), m
  int threads_ = 1;
  double time_ = 0;

  NeighborList list_;
  CellGrid grid_;
  std::vector<Vec3d> wall_spring_;             // tangential springs with walls, m   (n x n_walls)
  std::vector<double> x_ref_, y_ref_, z_ref_;  // positions at the last rebuild, m  (n each)
  std::vector<std::uint8_t> reset_;            // grains whose history must not be carried (teleported)  (n)
  bool force_rebuild_ = true;
  BackendCounters counters_;
};

}  // namespace sg
