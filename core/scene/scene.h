// The constant description of a simulation, as read from a scene file (docs/scenes.md lists every key
// with its default). Nothing here changes while a simulation runs: what the GUI switches during a run
// (outlet, recycling) is the Simulation's run state, which starts from these settings.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scene/checkpoint_cadence.h"
#include "core/physics/material.h"
#include "core/physics/wall.h"

namespace sg {

using Vec3d = Vec3<double>;

// A grain given explicitly in a scene file.
struct ExplicitGrain {
  Vec3d position{0, 0, 0};          // m
  Vec3d velocity{0, 0, 0};          // m/s
  Vec3d angular_velocity{0, 0, 0};  // rad/s
  double radius = 0;                // m
  int material = 0;                 // index into Scene::materials
};

// Grain sizes of a generated scene.
struct SizeDistribution {
  enum class Kind { Monodisperse, Uniform, Gaussian } kind = Kind::Monodisperse;
  double diameter = 0;       // monodisperse diameter, m
  double min_diameter = 0;   // uniform / truncated-gaussian lower bound, m
  double max_diameter = 0;   // upper bound, m
  double mean_diameter = 0;  // gaussian mean, m
  double std_diameter = 0;   // gaussian standard deviation, m
  double largest() const { return kind == Kind::Monodisperse ? diameter : max_diameter; }
  double smallest() const { return kind == Kind::Monodisperse ? diameter : min_diameter; }
};

// The quasi-2D flat-bottomed hopper of the seed paper: x across the width L, y through the thickness W
// (front and back walls), z up; the bottom is z = 0 with a centred outlet slot of width D0 along x.
// Shape Cylinder is the 3D flat-bottomed cylindrical silo: axis z through x = y = 0, `width` is its
// diameter, `outlet_width` the diameter of the round outlet, `thickness` is unused (= width).
struct HopperSpec {
  enum class Shape { Quasi2D, Cylinder } shape = Shape::Quasi2D;
  double width = 0;         // L, m
  double thickness = 0;     // W, m
  double height = 0;        // H, m (walls reach this high; grains are recycled to just below it)
  double outlet_width = 0;  // D0, m
  int grain_count = 0;      // grains poured in
  int grain_material = 0;   // index into Scene::materials
  SizeDistribution sizes;
  int wall_material = 0;      // side, front and back walls
  int bottom_material = 0;    // the bottom plate
  double fill_spacing = 1.2;  // lattice spacing of the initial rain, in largest diameters
  // Cubic: layers straight above each other, s apart. Staggered: every other layer shifted by s/2 and
  // layers s/√2 apart (bcc): a dense start, as for benchmarks of settled packings.
  enum class Lattice { Cubic, Staggered } lattice = Lattice::Cubic;
  double settle_time = 0.4;  // s with the outlet closed before it opens
  enum class Discharge { Recycle, Delete } discharge = Discharge::Recycle;
  double removal_depth = 0;  // grains below z = −removal_depth leave the hopper, m
  bool planar = false;       // physics.dimensions = 2: one row of grains at y = W/2 (fill and recycling)
};

// Time-averaged fields near the outlet (core/stats/fields.h), sampled over the steady window.
struct StatisticsSpec {
  bool enabled = true;                           // hopper and silo scenes; particles scenes have no outlet
  double sample_every = 0.002;                   // s between snapshots
  double cell_size = 1.0;                        // cell edge, in largest grain diameters
  std::vector<double> epsilons{0.05, 0.1, 0.2};  // free-fall tolerances ε, |a − g| < ε|g|
  double epsilon = 0.1;                          // the ε of the free-fall arch (must be one of epsilons)
  double level = 0.5;                            // λ: the arch is the iso-line free-fall fraction = λ
  double height = 0;                             // top of the grid above the bottom, m (0: min(H, 10 D0))
  double min_samples = 20;                       // cells with fewer grain-samples are masked
  double contact_level = 1.0;                    // the contact-number arch: iso-line contacts per grain = this
  double acceleration_level = 0.5;  // the velocity arch: iso-line mean-flow downward acceleration = this |g|
};

// Stability detection (core/sim/health_monitor.h): what is checked, how often, and the limits.
struct StabilitySpec {
  bool enabled = true;
  double check_every = 1e-3;       // s of simulated time between checks
  double max_overlap = 0.25;       // grain–grain / grain–wall overlap limit, fraction of the (smaller) radius
  double domain_margin = 5.0;      // added around the domain's bounding box, largest grain diameters
  double speed_factor = 2.0;       // limit = this × the fastest fall the domain allows
  double energy_tolerance = 0.05;  // E_kin + E_pot may exceed the energy budget by this fraction
};

// [replicas]: independent copies of a hopper or silo scene in one run (core/scene/replicas.h). Each
// list has one entry per replica, or is empty (every replica keeps the scene's value).
struct ReplicaSpec {
  int count = 0;                     // 0: no [replicas] table (a run of the scene alone)
  std::vector<std::uint64_t> seeds;  // default: scene.seed + r
  std::vector<double> outlet_width;  // m (hopper.outlet_width or silo.outlet_diameter)
  std::vector<int> grain_count;      // grains.count
  int line = 0;                      // line of the [replicas] table in the scene file, for messages
};

struct Scene {
  std::string name;
  std::string source_path;  // file the scene came from ("<embedded>" for the built-in one)
  enum class Type { Hopper, Particles } type = Type::Particles;  // Hopper: quasi-2D hopper or silo
  bool silo = false;                                             // scene.type = "silo" (a Hopper of shape Cylinder)
  std::uint64_t seed = 1;

  // [time]
  double dt = 0;                     // s, absolute, if given (exclusive with dt_fraction)
  double dt_fraction = 0;            // dt as a fraction of the Rayleigh time, if given
  double end_time = 0;               // simulated time to run, s
  bool allow_unsafe_dt = false;      // permit dt > 0.5 T_R
  double expected_impact_speed = 0;  // m/s, for the Hertz contact time; 0 = derived (see docs)

  // [output]
  double snapshot_every = 0;           // s between VTK snapshots (0: none)
  double timeseries_every = 0;         // s between time-series rows
  CheckpointCadence checkpoint_every;  // output.checkpoint_every (default every 5 min of wall time)

  // [physics]
  Vec3d gravity{0, 0, -9.81};                                       // m/s²
  NormalForceModel normal_model = NormalForceModel::NonAttractive;  // see contact_law.h
  double neighbor_skin = 0.3;                                       // Verlet skin, in largest grain diameters
  // physics.rebuild_trigger: the Verlet list is rebuilt once a grain has moved this fraction of the skin
  // since the last rebuild. 0.5 (default) misses no contact: two grains closing on each other then
  // close by less than the skin. Larger values rebuild less often and may miss contacts (a speed
  // against accuracy trade that `sandglass accuracy --rebuild` measures).
  double rebuild_trigger = 0.5;
  // physics.rotation = false: grains never spin (ω stays 0, torques are not integrated); a model
  // choice, honoured by every force loop. Needs every initial angular velocity to be 0.
  bool rotation = true;
  // physics.dimensions = 2: every grain moves in one plane y = const (x, z and the spin ω_y only). Not
  // a model change: a scene that passes the check (degrees_of_freedom.h) stays in its plane under the
  // general 3D loop too; both backends then run loops (kernels) that skip the other degrees of freedom.
  int dimensions = 3;
  std::optional<double> removal_below_z;  // grains whose centre falls below this z are removed, m

  // [flow]
  double steady_after = 0.3;  // s after the outlet opens before the flow-rate window starts

  // [statistics]
  StatisticsSpec statistics;

  // [stability]
  StabilitySpec stability;

  // [replicas]
  ReplicaSpec replicas;

  std::vector<Material> materials;
  // Pair restitution and friction, indexed [a * materials.size() + b] (symmetric).
  std::vector<double> pair_restitution, pair_friction;

  std::vector<Wall<double>> walls;    // explicit walls, plus the hopper's when type = Hopper
  std::vector<ExplicitGrain> grains;  // explicit grains (type = Particles)
  std::optional<HopperSpec> hopper;   // type = Hopper

  // Index of the wall that carries the outlet slot (hopper bottom), −1 if none.
  int outlet_wall = -1;

  double pair_e(int a, int b) const { return pair_restitution[a * materials.size() + b]; }
  double pair_mu(int a, int b) const { return pair_friction[a * materials.size() + b]; }
};

}  // namespace sg
