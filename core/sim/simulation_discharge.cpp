// Simulation's discharge: grains that left through the outlet are counted and recycled to the top of
// their replica's fill (or removed), and a gate closed during the discharge cuts the stream.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/sim/recycler.h"
#include "core/sim/simulation.h"

namespace sg {

void Simulation::handle_discharge() {
  if (!base().removal_below_z) return;
  double below = -std::numeric_limits<double>::infinity();
  for (const Lane& l : lanes_) below = std::max(below, *l.scene.removal_below_z);
  discharge(backend_->grains_below(below),
            [this](int r, const Vec3d& centre, double) { return centre.z < *lanes_[r].scene.removal_below_z; });
}

void Simulation::discharge(const GrainSelection& gone, const std::function<bool(int, const Vec3d&, double)>& leaves) {
  if (gone.size() == 0) return;
  // Each replica's share of the selection: replicas hold consecutive ranges of backend indices.
  std::vector<std::size_t> first(lanes_.size() + 1);
  for (int r = 0; r <= replica_count(); ++r) first[r] = backend_->replica_first(r);
  auto replica_of = [&first](std::size_t i) {
    return static_cast<int>(std::upper_bound(first.begin() + 1, first.end(), i) - first.begin()) - 1;
  };
  std::vector<GrainSelection> mine(lanes_.size());
  for (std::size_t k = 0; k < gone.size(); ++k) {
    const int r = replica_of(gone.index[k]);
    if (!leaves(r, gone.centre[k], gone.radius[k])) continue;
    GrainSelection& m = mine[r];
    m.index.push_back(gone.index[k]), m.centre.push_back(gone.centre[k]), m.velocity.push_back(gone.velocity[k]);
    m.spin.push_back(gone.spin[k]), m.radius.push_back(gone.radius[k]), m.mass.push_back(gone.mass[k]);
  }
  for (std::size_t r = 0; r < lanes_.size(); ++r) {
    for (double m : mine[r].mass) lanes_[r].discharged_mass += m;
    lanes_[r].discharged_grains += static_cast<std::int64_t>(mine[r].size());
  }
  if (switches_.recycling) {
    double level = std::numeric_limits<double>::infinity();
    for (const Lane& l : lanes_) level = std::min(level, recycling_obstacle_level(*l.scene.hopper));
    const TopLayer top = backend_->top_layer(level);
    // Each replica's top layer, above its own level, in the backend's order.
    std::vector<TopLayer> tops(lanes_.size());
    for (std::size_t k = 0; k < top.index.size(); ++k) {
      const int r = replica_of(top.index[k]);
      if (mine[r].size() == 0 ||
          !(top.centre[k].z + top.radius[k] >= recycling_obstacle_level(*lanes_[r].scene.hopper)))
        continue;
      TopLayer& t = tops[r];
      t.index.push_back(top.index[k]), t.centre.push_back(top.centre[k]), t.radius.push_back(top.radius[k]);
    }
    std::vector<std::size_t> index;
    std::vector<Vec3d> spots;
    for (int r = 0; r < replica_count(); ++r) {
      if (mine[r].size() == 0) continue;
      Lane& l = lanes_[r];
      const std::vector<Vec3d> placed = place_at_top(tops[r], mine[r].index, mine[r].radius, *l.scene.hopper, l.rng);
      l.health.on_relocation(mine[r], placed);
      index.insert(index.end(), mine[r].index.begin(), mine[r].index.end());
      spots.insert(spots.end(), placed.begin(), placed.end());
    }
    backend_->relocate_grains(index, spots);
  } else {
    std::vector<char> keep(backend_->grain_count(), 1);
    for (const GrainSelection& m : mine)
      for (std::size_t i : m.index) keep[i] = 0;
    backend_->remove_grains(keep);
  }
}

// A knife gate: grains that overlap the closing gate (centre within a radius of the outlet's plane and
// inside the slot or hole) would be pushed out of it at once by the whole overlap and blow the run up;
// they are cut out of the stream instead and leave as discharged grains, recycled to the top when
// recycling is on. The outlet's plane is each replica's own (its outlet width may differ).
void Simulation::close_through_the_stream() {
  double reach = -std::numeric_limits<double>::infinity();
  for (const Lane& l : lanes_) {
    const Wall<double>& w = l.scene.walls.at(l.scene.outlet_wall);
    reach = std::max(reach, w.origin.z + l.scene.hopper->sizes.largest());
  }
  discharge(backend_->grains_below(reach), [this](int r, const Vec3d& c, double radius) {
    const Wall<double>& w = lanes_[r].scene.walls[lanes_[r].scene.outlet_wall];
    const Vec3d rel = c - w.origin;
    const double off = glm::dot(rel, w.normal);
    if (!(std::abs(off) < radius)) return false;
    if (w.kind == WallKind::Disc) return glm::length(rel - off * w.normal) < w.slot_half_width;
    return std::abs(glm::dot(rel, w.axis_u)) < w.slot_half_width;
  });
}

void Simulation::set_outlet_open(bool open) {
  if (base().outlet_wall < 0) throw std::logic_error("set_outlet_open: the scene has no outlet");
  switches_.open_step = UINT64_MAX;  // no automatic opening after a manual command
  if (!open && switches_.outlet_open) close_through_the_stream();
  backend_->set_slot_open(base().outlet_wall, open);
  for (Lane& l : lanes_) l.health.set_slot_open(base().outlet_wall, open);
  switches_.outlet_open = open;
  if (open && open_time_ < 0) open_time_ = static_cast<double>(step_) * base().dt;
}

}  // namespace sg
