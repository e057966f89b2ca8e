// A field of a fields.csv (written by a run, core/stats/fields.h) read back as a contour grid: what
// `sandglass render --heat-map FIELDS.csv` draws over a snapshot. The same grid that field_grid() makes
// from the accumulator: cells with fewer than `min_samples` samples masked, axisymmetric (r–z) fields
// mirrored to x = ±r.
#pragma once

#include <string>

#include "core/stats/arch.h"
#include "core/stats/contour.h"

namespace sg {

// `epsilon`: which free_fall_fraction_eps_<ε> column (FreeFall only). Throws std::runtime_error naming
// the file, and the line and column where it is one, for a file that cannot be read, lacks a column,
// holds a value that is not a number, or whose cells do not form a regular grid.
Grid2D read_field_grid(const std::string& path, FieldKind kind, double epsilon, double min_samples);

}  // namespace sg
