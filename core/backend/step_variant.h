// Which compiled variant of the step loops a scene runs, chosen once from the scene by both backends,
// and the dispatch from that run-time choice to the compile-time switches of grain_forces() and
// kick_grain()/drift_grain(): the CPU backend's OpenMP loops and the CUDA backend's kernel launches
// go through the same two functions.
#pragma once

#include <type_traits>

#include "core/scene/scene.h"

namespace sg {

// True when every grain–grain and grain–wall pair of the scene has μ = 0.
bool scene_is_frictionless(const Scene& scene);

struct StepVariant {
  bool rotation = true;  // physics.rotation; false: ω is never integrated (1/I = 0), by every variant
  bool friction = true;  // false: μ = 0 everywhere, only the normal force acts (no springs, no spins)
  bool spin = true;      // false: rotation off or no friction: spins not read, torques not summed, ω not kicked
  bool planar = false;   // physics.dimensions = 2: y, v_y, ω_x, ω_z neither read nor written
};

// The variant for `scene`. Rotation off is a model setting that every variant honours; the rest are
// specialisations, all off with specialise = false (BackendOptions::specialise: tests and
// `bench --specialisations` time them against the general loops).
inline StepVariant choose_step_variant(const Scene& scene, bool specialise) {
  StepVariant v;
  const bool frictionless = specialise && scene_is_frictionless(scene);
  v.rotation = scene.rotation;
  v.friction = !frictionless;
  v.spin = !frictionless && !(specialise && !scene.rotation);
  v.planar = specialise && scene.dimensions == 2;
  return v;
}

template <bool b>
using Switch = std::bool_constant<b>;

// Calls f(Switch<kFriction>, Switch<kSpin>, Switch<kPlanar>) for the force variant (the frictionless
// variant has no spin: 6 combinations).
template <class F>
void with_force_variant(const StepVariant& v, F&& f) {
  if (!v.friction)
    v.planar ? f(Switch<false>{}, Switch<false>{}, Switch<true>{})
             : f(Switch<false>{}, Switch<false>{}, Switch<false>{});
  else if (!v.spin)
    v.planar ? f(Switch<true>{}, Switch<false>{}, Switch<true>{}) : f(Switch<true>{}, Switch<false>{}, Switch<false>{});
  else
    v.planar ? f(Switch<true>{}, Switch<true>{}, Switch<true>{}) : f(Switch<true>{}, Switch<true>{}, Switch<false>{});
}

// Calls f(Switch<kSpin>, Switch<kPlanar>) for the kick and drift variant.
template <class F>
void with_motion_variant(const StepVariant& v, F&& f) {
  if (v.spin) v.planar ? f(Switch<true>{}, Switch<true>{}) : f(Switch<true>{}, Switch<false>{});
  else v.planar ? f(Switch<false>{}, Switch<true>{}) : f(Switch<false>{}, Switch<false>{});
}

}  // namespace sg
