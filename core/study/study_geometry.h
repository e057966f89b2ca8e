// The outlets of a study (`sandglass study`) and the hopper each one runs in; the outlet list is also
// `sandglass sweep`'s.
//
// Lin et al. (2014), after Beverloo, state that the flow rate depends neither on the hopper's width nor
// on the bed's depth once both exceed 2.5 D0. A study keeps both at least `factor` × D0 at every
// outlet: a hopper narrower than factor × D0 is widened to it, rounded up to a whole number of the
// fields' cells (statistics.cell_size; its height stays), and the grain count
// follows the cross-section so that the bed stays as deep as the scene's, or is raised to factor × D0
// where that is deeper. The depth is estimated from the grains' volume at a nominal packing
// (kNominalPacking); the study measures the settled depth after the run (study.json).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace sg {

constexpr double kStudySizeFactor = 2.5;  // width and bed depth ≥ this × D0 (Lin et al. 2014)
// Solid fraction assumed for the settled bed: random packing of spheres is 0.60–0.64, lowered near
// flat walls, so that the bed is, if anything, deeper than estimated. Discs in a planar hopper
// (physics.dimensions = 2) pack to an area fraction of about 0.82.
constexpr double kNominalPacking = 0.60;
constexpr double kNominalPacking2D = 0.82;

struct OutletGeometry {
  double outlet_width = 0;    // D0, m (silo: the outlet's diameter)
  double width = 0;           // L, m (silo: its diameter)
  double height = 0;          // H, m: the walls' height (the scene's)
  int grains = 0;             // grains.count
  double bed_depth = 0;       // estimated settled depth of the bed, m
  double fill_top = 0;        // top of the rained-in fill, m (≤ height)
  bool widened = false;       // L was raised to factor × D0 (rounded up to whole statistics cells)
  bool grains_added = false;  // more grains than the scene's bed depth needs, to reach factor × D0
};

// Outlet widths from a list such as "4d,6d,0.03": in grain diameters d (`diameter`, m) or metres.
// Throws std::runtime_error naming `flag` and the item that is not a width, an empty item ("4d,,6d",
// "4d,6d,"), a width below one grain diameter (no grain could pass), or a width given twice.
std::vector<double> parse_outlet_widths(const std::string& list, double diameter, const std::string& flag);

// "outlet_6d": the folder of an outlet, its width in grain diameters to 3 significant digits.
std::string outlet_label(double outlet_width, double diameter);

// Estimated settled depth of `grains` grains of the scene's mean grain size in its hopper made `width`
// wide, m: grain volume / (kNominalPacking × cross-section), or for a planar hopper grain area /
// (kNominalPacking2D × width). `s` is a hopper or silo scene with its fill.
double estimated_bed_depth(const Scene& s, int grains, double width);

// The geometry of outlet D0 = `outlet_width` (m) for the hopper or silo scene `base`. Throws
// std::runtime_error naming the outlet, the file and the key to change (hopper.height, or
// silo.height) when the fill that the rule needs does not fit below the walls' top.
OutletGeometry plan_outlet_geometry(const Scene& base, double outlet_width, double factor = kStudySizeFactor);

// `base` with that geometry, filled again with `seed` (also the recycler's seed), without [replicas]:
// what `sandglass run` gives for a scene file with these hopper.width, outlet width and grains.count
// and `--seed seed`.
Scene outlet_scene(const Scene& base, const OutletGeometry& g, std::uint64_t seed);

}  // namespace sg
