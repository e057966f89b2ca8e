// Stability detection for a run: the limits a scene implies, the energy budget, and the error a
// violation raises. Simulation owns one and calls it at the scene's stability.check_every.
//
// Energy: with gravity as the only field and walls at rest, nothing but the driver adds energy, so
// E = E_kin + E_pot(gravity) can never exceed its start value plus what recycling injects (a grain
// lifted from below the outlet to the top, at rest). Contacts only store and dissipate. E_pot is
// measured from the lowest point of the domain box, so every grain's share is ≥ 0 and deleting grains
// only lowers E. The check: E ≤ (1 + energy_tolerance) × budget + a floor of one diameter's fall of
// the whole mass × tolerance. (Elastic energy stored in contacts is not in E; it came from the budget.)
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"

namespace sg {

class ByteWriter;
class ByteReader;

// The limits of `scene`: the domain box (hopper/silo walls, or the reach of the explicit grains over
// end_time) with its margin, the speed of the fastest fall through it × speed_factor, the overlap
// limit, the walls and gravity.
HealthLimits health_limits(const Scene& scene);

// Thrown by Simulation when a check fails. what() is describe(report).
class InstabilityError : public std::runtime_error {
 public:
  InstabilityError(const HealthReport& report, std::uint64_t last_good_step, double last_good_time);
  const HealthReport& report() const { return report_; }
  std::uint64_t last_good_step() const { return last_good_step_; }
  double last_good_time() const { return last_good_time_; }  // s

 private:
  HealthReport report_;
  std::uint64_t last_good_step_;
  double last_good_time_;
};

// Thrown by Simulation when a time-series sample finds non-finite energies although the stability
// checks are off ([stability] enabled = false): the run has blown up and no last good state was kept.
class BlownUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HealthMonitor {
 public:
  explicit HealthMonitor(const Scene& scene);

  bool enabled() const { return enabled_; }
  const HealthLimits& limits() const { return limits_; }
  void set_slot_open(int wall, bool open) { limits_.walls.at(wall).slot_open = open; }

  // Energy that moving grains `index` of `v` to `spots` at rest adds, Σ m (−g)·(x_new − x_old) − E_kin,
  // goes into the budget; the domain grows to include the spots (with the margin).
  void on_relocation(const GrainSelection& movers, const std::vector<Vec3d>& spots);

  // Check the backend's state. The first call sets the energy budget. Passing: the backend keeps the
  // state as its checkpoint. Failing: throws InstabilityError naming the last passing check.
  void check(Backend& backend, std::uint64_t step, double time);
  // The energy check added to a backend's report of this monitor's grains (one replica's), at `step`:
  // returns the report with the step, the time and any energy violation. The first call sets the
  // budget; a passing report becomes the last good step. (check() is this plus the checkpoint.)
  HealthReport judge(HealthReport report, std::uint64_t step, double time);
  std::uint64_t last_good_step() const { return good_step_; }
  double last_good_time() const { return good_time_; }  // s

  // E_kin + E_pot (from the domain's lowest point) of the last check, and the budget, J.
  double last_energy() const { return last_energy_; }
  double energy_budget() const { return budget_; }
  std::uint64_t checks() const { return checks_; }
  double seconds() const { return seconds_; }  // wall time spent in checks and checkpoints, s

  // What the checks so far changed (the grown domain, open slots, budget, counts), for checkpoints.
  void save(ByteWriter& out) const;
  void restore(ByteReader& in);

 private:
  bool enabled_ = false;
  HealthLimits limits_;
  double tolerance_ = 0;
  double lowest_potential_per_kg_ = 0;  // g·c at the box corner c lowest along g, J/kg
  double diameter_ = 0;                 // largest grain diameter, m
  double margin_ = 0;                   // domain margin, m
  double speed_factor_ = 1;
  double budget_ = 0, last_energy_ = 0;  // J
  std::uint64_t checks_ = 0;
  double seconds_ = 0;
  std::uint64_t good_step_ = 0;
  double good_time_ = 0;
};

}  // namespace sg
