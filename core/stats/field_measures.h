// What `sweep` and `study` read off the time-averaged fields (fields.h): the bulk density of the bed,
// the fields along a horizontal line at a chosen height, the mass flux through a horizontal plane, and
// the fields of several runs summed into one (the ensemble average of a study's seeds).
//
// Frame: the hopper's, outlet plane at z = 0. Heights between two cell rows are interpolated linearly
// between the rows' centres (a height below the lowest or above the highest centre takes that row).
// Fields are as FieldAccumulator::cell() averages them; min_samples masks sparse cells as in arch.h.
#pragma once

#include <vector>

#include "core/scene/scene.h"
#include "core/stats/fields.h"

namespace sg {

// Bulk density, kg/m³: mean solid fraction × grain density over the well-sampled cells of the bed,
// leaving out the two cell rows on the bottom plate (wall layering) and the column |u| ≤ D0 above the
// outlet (dilated flow); cells below a solid fraction of 0.3 (the loose surface, the jet) are not bulk
// either. 0 when no cell qualifies. `s` is a hopper or silo scene (its outlet, grain density and
// statistics.min_samples).
double bulk_density(const FieldAccumulator& f, const Scene& s);

// The fields at one point of a horizontal line.
struct ProfilePoint {
  double u = 0;          // x (quasi-2D) or r (axisymmetric) of the cell centres, m
  double vz = 0;         // mean vertical velocity, m/s (negative: downwards)
  double packing = 0;    // solid fraction
  double free_fall = 0;  // share of free-falling grains at the chosen ε
  double contacts = 0;   // contacts per grain
  bool valid = false;    // a cell of the two rows has ≥ min_samples grain-samples (the packing is always set)
};

// The line z = `z` (m) across the grid: one point per cell column, interpolated between the two rows'
// cells where both have ≥ min_samples grain-samples, taken from the one that has where only one has (at
// z = 0 beside the outlet: the bed on the plate). `epsilon_index` picks the free-fall fraction (an index
// into f.epsilons()).
std::vector<ProfilePoint> horizontal_profile(const FieldAccumulator& f, double z, int epsilon_index,
                                             double min_samples);

// Downward mass flow through the plane z = `z`, kg/s: Σ over the columns of −ρ_s φ v_z A, with A the
// column's horizontal cross-section (Δx × thickness for quasi-2D grids, the annulus 2π r Δr for r–z
// grids) and φ v_z of each cell (the solid fraction × the grains' mean v_z: the mean volume flux density
// of the cell, exact for one grain size). Every cell counts, however few samples it has: masking would
// drop flux.
double plane_mass_flux(const FieldAccumulator& f, double z, double grain_density);

// The sums of several accumulators over one grid, as if one run had taken all their snapshots: the
// ensemble average of seeds. Throws std::invalid_argument for none, or grids or ε lists that differ.
FieldAccumulator summed_fields(const std::vector<const FieldAccumulator*>& parts);

}  // namespace sg
