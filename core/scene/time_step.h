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
};

// The limits of the dt check, as fractions of T_R.
constexpr double kDtWarnFraction = 0.2;
constexpr double kDtRefuseFraction = 0.5;

// Evaluate T_R and t_c for the scene's grains and resolve dt (absolute or dt_fraction × T_R).
TimeStepReport compute_time_step(const Scene& scene);

// Set the scene's dt to `fraction` × T_R (as time.dt_fraction would), replacing any absolute dt.
void set_dt_fraction(Scene& scene, double fraction);

}  // namespace sg
