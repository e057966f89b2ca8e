// The table of `sandglass accuracy`: one row per (case, configuration) with its run time and its error,
// the Pareto front of run time against error, and the CSV and text forms of the table.
//
// A configuration is (backend, precision, dt / T_R, neighbour skin, rebuild policy). A case is what
// the error is measured on: "impact" (the worst relative error over the checked Chung & Ooi rows),
// "hopper_flow_rate" and "hopper_arch_height" (relative to a converged reference run of the hopper).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sg {

struct AccuracyRow {
  std::string case_name;             // "impact", "hopper_flow_rate", "hopper_arch_height"
  std::string backend;               // the backend's name: "cpu", "cuda-float", "cuda-double"
  std::string precision;             // "double" or "float"
  double dt_over_rayleigh = 0;       // dt / T_R
  double skin = 0;                   // neighbour skin, largest grain diameters
  std::string rebuild = "half_skin"; // rebuild_policy_name(physics.rebuild_trigger)
  bool reference = false;            // the converged reference run: error 0 by definition, never on the front
  double wall_seconds = 0;           // wall time of the configuration's runs, s
  double cpu_seconds = 0;            // CPU time of this process over them (all threads), s: on a shared
                                     // machine less disturbed by other jobs than the wall time
  double particle_steps_per_second = 0;
  double value = std::numeric_limits<double>::quiet_NaN();            // measured (hopper: kg/s or m)
  double reference_value = std::numeric_limits<double>::quiet_NaN();  // the reference run's value
  double error = std::numeric_limits<double>::quiet_NaN();            // signed relative error
  double uncertainty = std::numeric_limits<double>::quiet_NaN();      // 1σ of `error` where statistical
  std::string detail;                // impact: the worst row; hopper: why a value is missing
  bool pareto = false;               // set by mark_pareto_front()

  // The error is smaller than its statistical uncertainty: it says nothing about the configuration.
  bool within_noise() const { return std::isfinite(uncertainty) && std::abs(error) <= uncertainty; }
};

// The rebuild column: "half_skin" for the default trigger 0.5 (no contact missed), else "<f>_skin".
std::string rebuild_policy_name(double trigger);

// Marks, within each case, the rows on the Pareto front of wall time against |error|: rows with a
// finite error for which no other (non-reference) row of the case is both faster and more accurate.
void mark_pareto_front(std::vector<AccuracyRow>& rows);

// accuracy.csv: a header and one line per row; NaN is written as "n/a".
std::string accuracy_csv(const std::vector<AccuracyRow>& rows);

// The printed table: the same rows, the front marked with '*', rows within noise flagged.
std::string accuracy_text_table(const std::vector<AccuracyRow>& rows);

}  // namespace sg
