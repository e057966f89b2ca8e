// Time-averaged fields on a grid near the outlet (Lin et al. 2014): mean velocity, speed, packing
// fraction, contacts per grain, the share of free-falling grains (for several ε at once) and of grains
// without contacts, with the sample counts that let sparse cells be masked.
//
// Quasi-2D hoppers use an x–z grid through the whole thickness; 3D silos an axisymmetric r–z grid
// (r = distance from the axis). A grain counts in the cell of its centre; it is free-falling when its
// acceleration a = F/m is within ε|g| of gravity, |a − g| < ε|g| (F includes gravity, so a contact-free
// grain has a = g exactly).
#pragma once

#include <string>
#include <vector>

#include "core/physics/hd.h"
#include "core/stats/grain_sample.h"
#include "core/state/particle_state.h"

namespace sg {

struct FieldGrid {
  bool axisymmetric = false;  // r–z (silo) instead of x–z
  double u0 = 0, z0 = 0;      // lower corner: x (or r = 0) and z of the grid, m
  double cell = 0;            // cell edge, m
  int nu = 0, nz = 0;         // cells along x (or r) and z
  double thickness = 0;       // quasi-2D: hopper thickness W, m (cell volume = cell² W)
  double u_centre(int i) const { return u0 + (i + 0.5) * cell; }
  double z_centre(int k) const { return z0 + (k + 0.5) * cell; }
  double cell_volume(int i) const;  // m³
  int centre_column() const;        // the column holding x = 0 (r–z: the innermost ring)
  FieldGridParams params() const { return {axisymmetric ? 1 : 0, u0, z0, cell, nu, nz}; }
};

struct CellAverages {
  double samples = 0;             // grain-samples that fell in the cell
  double snapshots = 0;           // snapshots taken (same for every cell)
  double vx = 0, vz = 0;          // mean velocity (vx: radial velocity for r–z grids), m/s
  double speed = 0;               // mean |v|, m/s
  double packing_fraction = 0;    // mean solid fraction of the cell
  double contacts = 0;            // mean contacts per grain
  std::vector<double> free_fall;  // share of free-falling grains, one per ε
  double no_contact = 0;          // share of grains without contacts
};

class FieldAccumulator {
 public:
  FieldAccumulator(const FieldGrid& grid, Vec3<double> gravity, std::vector<double> epsilons);

  // Add one snapshot of the grains (host view).
  void add(const ParticleView& v);
  // Add sums made elsewhere (the CUDA backend samples on the device): cells x sums_per_cell() values
  // in the layout of grain_sample.h (FieldSum order, then one free-fall count per ε), over
  // `snapshots` snapshots.
  void add_sums(const std::vector<double>& cell_sums, double snapshots);
  int sums_per_cell() const { return kFieldSumsFixed + static_cast<int>(eps_.size()); }
  std::size_t snapshots() const { return static_cast<std::size_t>(snapshots_); }
  double snapshot_weight() const { return snapshots_; }      // as add_sums() takes it
  const std::vector<double>& sums() const { return sums_; }  // (cells x sums_per_cell()), for comparisons
  // Replace the sums and the snapshot weight with saved ones (checkpoints), bit for bit; throws
  // std::invalid_argument when `sums` does not fit the grid.
  void restore(std::vector<double> sums, double snapshots);

  const FieldGrid& grid() const { return grid_; }
  const Vec3<double>& gravity() const { return gravity_; }  // m/s²
  const std::vector<double>& epsilons() const { return eps_; }
  CellAverages cell(int i, int k) const;

 private:
  FieldGrid grid_;
  Vec3<double> gravity_;
  std::vector<double> eps_;
  std::vector<double> sums_;  // (cells x sums_per_cell())
  double snapshots_ = 0;
};

// fields.csv: one row per cell, with every average and the sample count.
std::string fields_csv(const FieldAccumulator& f);

}  // namespace sg
