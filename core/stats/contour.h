// Iso-lines of a coarse-grained 2D field (x horizontal, z up) and the statistical free-fall arch.
//
// The free-fall arch (FFA) of Lin et al. (Physica A 2014) is the dome above a hopper outlet below which
// grains fall freely. Measured statistically, it is an iso-line (typically 0.5) of the free-fall
// fraction binned on a regular x–z grid over the outlet. This file turns such a grid into polylines
// (marching squares), picks the one that spans the outlet, reads its height at the centre and gives the
// ideal semicircular arch of diameter D0 to compare with.
//
// Frame: Sandglass's hopper frame, outlet plane at z = 0 with the slot |x| < D0/2. All lengths in m.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace sg {

// A scalar field on a regular grid, sampled at cell centres. Cell (i, k) has its centre at
// (x0 + (i + 0.5) cell, z0 + (k + 0.5) cell) and its value at value[k * nx + i] (row-major, rows of
// constant z). `valid` masks sparse cells (too few samples to trust): an invalid cell never takes part
// in a contour. An empty `valid` means every cell is valid; a non-finite value is treated as invalid.
struct Grid2D {
  double x0 = 0, z0 = 0;     // lower-left corner of cell (0, 0), m
  double cell = 1;           // cell edge length, m
  int nx = 0, nz = 0;        // cells along x and z
  std::vector<double> value; // field value per cell                      (nz x nx)
  std::vector<char> valid;   // 1 = trusted, 0 = masked; empty = all valid (nz x nx)

  double at(int i, int k) const { return value[static_cast<std::size_t>(k) * nx + i]; }
  bool is_valid(int i, int k) const;
  double x_centre(int i) const { return x0 + (i + 0.5) * cell; }  // m
  double z_centre(int k) const { return z0 + (k + 0.5) * cell; }  // m

  // Problems a caller can act on (sizes that do not match nx·nz, a cell that is not > 0); empty if fine.
  std::vector<std::string> validate() const;
};

// A chain of points. A closed chain repeats its first point at the end, so that consecutive pairs are
// always its segments.
struct Polyline {
  struct Point {
    double x = 0, z = 0;  // m
  };
  std::vector<Point> points;
  bool closed = false;
};

// Iso-lines f = level by marching squares on the dual grid, whose corners are the cell centres. A
// corner is "inside" when f ≥ level; crossings are placed by linear interpolation along the dual edges.
// The ambiguous saddle squares (inside corners diagonally opposite) are resolved by the mean of the four
// corners: if it is inside, the inside corners are joined through the middle and the two segments cut off
// the outside corners, otherwise they cut off the inside corners. Either way the two segments never
// cross. A dual square with any invalid corner produces nothing, so masked cells break a curve.
// Segments are joined into maximal chains through the dual edges they share (each edge carries at most
// one crossing, so chains never branch). Throws std::invalid_argument if grid.validate() is not empty.
std::vector<Polyline> iso_lines(const Grid2D& grid, double level);

// The statistical free-fall arch among iso-lines of the free-fall fraction, or nothing if none spans
// the outlet. Rule, with w = outlet_half_width and tol = 1.5 cell + 0.2 w:
//  - a "foot" is a point with |x| ≥ 0.8 w and |z − z_bottom| ≤ tol: where the arch rests on the outlet
//    edges (it can meet them on the outlet plane or a little up the walls);
//  - from each crossing of x = 0 above z_bottom, walk the line both ways to the first foot on each side,
//    never going below z_bottom − tol (a line that dives into the jet below the outlet is not an arch);
//  - a candidate is that foot-to-foot arc if its feet are on opposite sides of the outlet;
//  - among candidates, take the lowest at x = 0 (by height_at_centre). The free-fall region is the one
//    connected to the outlet, so its boundary is the first contour met going up from the outlet; higher
//    spanning contours bound pockets of noise inside the dense flow, and closed blobs away from the
//    outlet have no feet and are never candidates.
// Returns the arc as an open polyline from one foot to the other. `cell` is the grid's cell size; if
// 0 it is estimated as the longest segment of the lines (marching squares segments are at most √2
// cells long and most are close to one cell, so this errs on the tolerant side).
std::optional<Polyline> arch_spanning_outlet(const std::vector<Polyline>& lines, double outlet_half_width,
                                             double z_bottom, double cell = 0);

// z where the polyline crosses the vertical line x (linear interpolation along the crossing segment);
// the highest crossing if there are several, NaN if it never crosses. With the outlet plane at z = 0
// this is the arch height h at the outlet centre.
double height_at_centre(const Polyline& line, double x = 0);

// The ideal free-fall arch: the semicircle of radius D0/2 = outlet_half_width centred on the outlet
// centre (0, 0), from (−D0/2, 0) over the top to (+D0/2, 0), with `points` ≥ 2 equally spaced in angle.
// Throws std::invalid_argument for points < 2 or a half-width that is not > 0.
Polyline ideal_arch(double outlet_half_width, int points);

}  // namespace sg
