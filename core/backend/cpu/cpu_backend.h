// CPU backend: OpenMP over grains, structure-of-arrays state in double precision. Deterministic: every
// grain sums its own forces in a fixed order, so results are bit-identical for any thread count.
#pragma once

#include "core/backend/backend.h"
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
  // Each step's loops are specialised at compile time for what the scene needs (chosen in the
  // constructor): kFriction = false evaluates only the normal force; kSpin = false neither reads nor
  // integrates spins (μ = 0, or physics.rotation = false); kPlanar skips v_y, ω_x, ω_z and y
  // (physics.dimensions = 2).
  void compute_forces();
  template <bool kFriction, bool kSpin, bool kPlanar>
  void compute_forces_as();
  void rebuild();
  void kick(double half_dt);
  template <bool kSpin, bool kPlanar>
  void kick_as(double half_dt);
  double drift_and_max_displacement2();
  template <bool kPlanar>
  double drift_as();

  ParticleState state_;
  std::vector<Wall<double>> walls_;
  std::vector<PairMaterial<double>> grain_pairs_;  // [material_i * n_materials + material_j]
  std::vector<PairMaterial<double>> wall_pairs_;   // [grain material * n_walls + wall]
  int n_materials_ = 0;
  Vec3d gravity_{0, 0, 0};
  double dt_ = 0;
  double skin_ = 0;              // absolute Verlet skin, m
  double trigger_ = 0;           // a displacement beyond this since the last rebuild rebuilds, m
  bool clamp_normal_ = false;
  bool frictionless_ = false;    // the scene has μ = 0 everywhere: springs and spin are skipped
  bool rotation_ = true;         // physics.rotation; false: ω is never integrated (every loop honours it)
  bool spinless_ = false;        // rotation off, specialised: spins are not read, torques not summed
  bool planar_ = false;          // physics.dimensions = 2, specialised: y, v_y, ω_x, ω_z are skipped
  double plane_y_ = 0;           // the plane of a 2D scene (every grain's y), m
  int threads_ = 1;
  double time_ = 0;

  NeighborList list_;
  CellGrid grid_;
  std::vector<Vec3d> wall_spring_;   // tangential springs with walls, m   (n x n_walls)
  std::vector<double> x_ref_, y_ref_, z_ref_;  // positions at the last rebuild, m  (n each)
  std::vector<char> reset_;          // grains whose history must not be carried (teleported)  (n)
  bool force_rebuild_ = true;
  BackendCounters counters_;
};

}  // namespace sg
