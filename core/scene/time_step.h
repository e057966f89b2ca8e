// The time step of a scene, and the characteristic times it is judged against.
#pragma once

#include <string>

#include "core/scene/scene.h"

namespace sg {

struct TimeStepReport {
  double rayleigh_time = 0;   // smallest T_R over the grain materials and sizes, s
  double contact_time = 0;    // Hertz contact time of the two smallest grains at impact_speed, s
  double impact_speed = 0;    // m/s (the scene's expected_impact_speed, or derived; see docs)
  std::string impact_speed_source;  // "scene" or how it was derived
  double dt = 0;              // chosen step, s
  double dt_over_rayleigh = 0;
  double dt_over_contact = 0;
  // The explicit integrator's stability limit with the contacts' viscous damping (docs/physics.md,
  // "Time step and damping"): the smallest over the grain–grain and grain–wall pairs in use of
  // 2 (√(1 + ζ²) − ζ) / ω, ω of the normal mode at the deepest overlap of a (damped) impact at
  // impact_speed. Infinite when no pair is judged (no grains or no speed).
  double stable_dt = 0;             // s
  double stable_damping_ratio = 0;  // ζ of the mode that sets stable_dt (0: undamped)
  std::string stable_dt_pair;       // "glass–perspex": the pair that sets it
};

// The limits of the dt check, as fractions of T_R.
constexpr double kDtWarnFraction = 0.2;
constexpr double kDtRefuseFraction = 0.5;

// Evaluate T_R and t_c for the scene's grains and resolve dt (absolute or dt_fraction × T_R).
TimeStepReport compute_time_step(const Scene& scene);

// ω dt at the stability limit of the velocity-Verlet step (kick, drift, forces, kick) for an oscillator
// of angular frequency ω and damping ratio ζ whose dashpot reads the half-kicked velocity, as the
// contact law does: 2 (√(1 + ζ²) − ζ); 2 undamped (docs/physics.md derives it).
double damped_step_limit(double zeta);

// Set the scene's dt to `fraction` × T_R (as time.dt_fraction would), replacing any absolute dt.
void set_dt_fraction(Scene& scene, double fraction);

}  // namespace sg
