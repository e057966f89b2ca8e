#include "core/study/study_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/io/text.h"
#include "core/physics/sphere.h"
#include "core/scene/hopper_builder.h"

namespace sg {

namespace {

bool is_silo(const HopperSpec& h) { return h.shape == HopperSpec::Shape::Cylinder; }

// Horizontal cross-section of the hopper made `width` wide, m² (planar: the strip's width, m).
double cross_section(const HopperSpec& h, double width) {
  if (h.planar) return width;
  return is_silo(h) ? 0.25 * kPi * width * width : width * h.thickness;
}

std::string text(double v) { return printf_string("%.4g", v); }

}  // namespace

std::vector<double> parse_outlet_widths(const std::string& list, double d, const std::string& flag) {
  std::vector<double> out;
  std::vector<std::string> labels;
  for (const std::string& item : split_list(list)) {
    const bool in_d = !item.empty() && item.back() == 'd';
    double v = 0;
    if (item.empty())
      throw std::runtime_error(flag + ": \"" + list +
                               "\" has an empty item (a comma too many?); give widths separated by single commas, "
                               "e.g. 4d,6d (grain diameters) or 0.016 (m)");
    if (!finite_number(in_d ? item.substr(0, item.size() - 1) : item, v) || !(v > 0))
      throw std::runtime_error(flag + ": \"" + item +
                               "\" is not a width; give e.g. 4d,6d (grain diameters) or 0.016 (m)");
    const double width = in_d ? v * d : v;
    // Below one grain diameter no grain can pass: the outlet would be a closed bottom.
    if (!(width >= d * (1 - 1e-12)))
      throw std::runtime_error(flag + ": \"" + item + "\" is " + printf_string("%.3g", width / d) +
                               " grain diameters; an outlet is at least one grain diameter (1d = " +
                               printf_string("%.4g", d) + " m, the largest grain): give e.g. 4d,6d or " +
                               printf_string("%.4g", 4 * d) + " (m)");
    const std::string label = outlet_label(width, d);
    if (std::find(labels.begin(), labels.end(), label) != labels.end())
      throw std::runtime_error(flag + ": \"" + item + "\" gives " + label + " a second time; list each outlet once");
    labels.push_back(label);
    out.push_back(width);
  }
  if (out.empty()) throw std::runtime_error(flag + ": no outlet widths; give e.g. 4d,6d (grain diameters)");
  return out;
}

std::string outlet_label(double outlet_width, double d) { return printf_string("outlet_%.3gd", outlet_width / d); }

double estimated_bed_depth(const Scene& s, int grains, double width) {
  const HopperSpec& h = *s.hopper;
  double size = 0;  // mean grain volume, m³ (planar: mean disc area, m²)
  for (const ExplicitGrain& g : s.grains) size += h.planar ? kPi * g.radius * g.radius : sphere_volume(g.radius);
  if (s.grains.empty()) return 0.0;
  size /= static_cast<double>(s.grains.size());
  return grains * size / ((h.planar ? kNominalPacking2D : kNominalPacking) * cross_section(h, width));
}

OutletGeometry plan_outlet_geometry(const Scene& base, double outlet_width, double factor) {
  if (!base.hopper) throw std::runtime_error(base.source_path + ": a study needs a hopper or silo scene");
  const HopperSpec& h0 = *base.hopper;
  OutletGeometry g;
  g.outlet_width = outlet_width;
  g.height = h0.height;
  // Widened to a whole number of statistics cells: the fields' grid spans the width from the left
  // wall, and a part-filled last column would read as a loose packing at the wall.
  const double cell = base.statistics.cell_size * h0.sizes.largest();
  g.width = std::max(h0.width, std::ceil(factor * outlet_width / cell - 1e-9) * cell);
  g.widened = g.width > h0.width;
  // As deep as the scene's bed (its grains spread over the new cross-section), or factor × D0.
  const double keep = std::round(h0.grain_count * cross_section(h0, g.width) / cross_section(h0, h0.width));
  const double per_grain = estimated_bed_depth(base, 1, g.width);  // m of bed per grain
  const double need = std::ceil(factor * outlet_width / per_grain);
  g.grains_added = need > keep;
  const double grains = std::max(keep, need);
  const std::string section = is_silo(h0) ? "silo" : "hopper";
  const std::string what = printf_string("outlet %.3gd (D0 = %s m)", outlet_width / h0.sizes.largest(),
                                         text(outlet_width).c_str());
  if (grains > 2e8)
    throw std::runtime_error(base.source_path + ": " + what + ": a bed " + text(factor) + " D0 deep needs " +
                             text(grains) + " grains, more than the 2e8 a scene may hold; leave out this outlet");
  g.grains = static_cast<int>(grains);
  g.bed_depth = estimated_bed_depth(base, g.grains, g.width);

  // The fill is rained in on a lattice below the walls' top: the same height for every seed.
  HopperSpec h = h0;
  h.width = g.width;
  if (is_silo(h)) h.thickness = g.width;
  h.outlet_width = outlet_width;
  h.grain_count = g.grains;
  std::vector<ExplicitGrain> fill;
  if (!rain_hopper_grains(h, base.seed, fill, g.fill_top))
    throw std::runtime_error(base.source_path + ": " + what + ": the " + std::to_string(g.grains) +
                             " grains of a bed " + text(g.bed_depth) + " m deep in a " + section + " " + text(g.width) +
                             " m wide need a fill " + text(g.fill_top) + " m high; raise " + section + ".height (now " +
                             text(h0.height) + " m) to at least " + text(g.fill_top) + " m, or leave out this outlet");
  return g;
}

Scene outlet_scene(const Scene& base, const OutletGeometry& g, std::uint64_t seed) {
  Scene s = base;
  s.replicas = ReplicaSpec{};
  HopperSpec& h = *s.hopper;
  h.width = g.width;
  if (is_silo(h)) h.thickness = g.width;
  h.outlet_width = g.outlet_width;
  h.grain_count = g.grains;
  rebuild_hopper_walls(s);
  double top = 0;
  if (!refill_hopper(s, seed, top))
    throw std::runtime_error(base.source_path + ": " + outlet_label(g.outlet_width, h.sizes.largest()) +
                             ": the fill does not fit below the walls' top (plan_outlet_geometry first)");
  return s;
}

}  // namespace sg
