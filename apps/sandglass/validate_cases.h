// The benchmarks of `sandglass validate`, Chung & Ooi (2011) impact tests 1, 2, 3, 5, 6 and 7: each runs
// its cases from the embedded validation scenes through a backend and appends one Row per compared
// quantity. validate.cpp prints and writes the rows; docs/validation.md lists the formulas.
//
// Index
//  [SECTION] Embedded data   the validation scenes and the reference table, compiled into the binary
//  [SECTION] Rows            one compared quantity of one case, and how it passes
//  [SECTION] The benchmarks  one function per test, each appending its rows
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/backend/backend.h"
#include "core/scene/scene.h"
#include "core/sim/impact_run.h"

namespace sg::app::validation {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr const char* kReferenceFile = "chung_ooi_reference.toml";

// ---------------------------------------------------------------------------------------------------
// [SECTION] Embedded data
// ---------------------------------------------------------------------------------------------------

// A scene of assets/scenes/validation/, e.g. "chung_ooi_1_glass.toml". Throws std::runtime_error when
// it is not embedded in this binary.
Scene validation_scene(const std::string& file);

// tests/data/chung_ooi_reference.toml: the tabulated expectations and every tolerance. Throws
// std::runtime_error when a value is missing or not a number.
class Reference {
 public:
  Reference();
  double number(const std::string& path) const;
  std::vector<double> list(const std::string& path) const;  // a non-empty array of numbers

 private:
  toml::table table_;
};

// ---------------------------------------------------------------------------------------------------
// [SECTION] Rows
// ---------------------------------------------------------------------------------------------------

// One case: a test, a material, a normal-force law and the value of what the test varies.
struct Case {
  std::string test;                             // "1", "2", "3", "5", "6", "7a", "7b"
  std::string material;                         // the grains' material
  std::string normal_force = "non_attractive";  // or "attractive" (physics.normal_force)
  std::string parameter;                        // what the test varies: "e", "psi", "omega0", "omega", or empty
  double value = kNaN;                          // its value
};

enum class Tolerance { Relative, Absolute };

// One compared quantity of a case. `checked` rows pass or fail; the others are informative: no closed
// form (expected = NaN, printed n/a) or a law the benchmark is not meant to match.
struct Row {
  Case c;
  std::string quantity;  // name with its unit, e.g. "delta_max_um"
  double measured = kNaN;
  double expected = kNaN;
  Tolerance kind = Tolerance::Relative;
  double tolerance = 0;  // on `error`
  bool checked = true;

  // Relative: (measured − expected) / |expected|; absolute: measured − expected (the quantity's unit).
  double error() const {
    const double d = measured - expected;
    return kind == Tolerance::Relative ? d / std::abs(expected) : d;
  }
  // A measurement that is NaN (the grains never separated) fails.
  bool passed() const { return std::abs(error()) <= tolerance; }
  const char* result() const { return !checked ? "info" : passed() ? "pass" : "fail"; }
};

struct Rows {
  std::vector<Row> rows;
  double particle_steps = 0;  // Σ grains × steps over the runs that made the rows
  void check(const Case& c, const std::string& quantity, double measured, double expected, Tolerance kind,
             double tolerance) {
    rows.push_back(Row{c, quantity, measured, expected, kind, tolerance, true});
  }
  void info(const Case& c, const std::string& quantity, double measured, double expected = kNaN) {
    rows.push_back(Row{c, quantity, measured, expected, Tolerance::Relative, 0, false});
  }
};

// One point of the test-5 curve.
struct CurvePoint {
  std::string material;
  double psi, psi_out, omega_out, contact_psi_out;
};

// ---------------------------------------------------------------------------------------------------
// [SECTION] The benchmarks
// ---------------------------------------------------------------------------------------------------

// What every benchmark runs with and where it appends its rows. `adjust`, when set, changes each scene
// just before it runs (`sandglass accuracy` sets dt / T_R there); the expected values are always those
// of the scene as written.
struct Context {
  const Reference& ref;
  std::string backend;
  BackendOptions options;
  Rows& out;
  std::function<void(Scene&)> adjust = nullptr;
  ImpactRecord run(const Scene& s) const {
    Scene run_scene = s;
    if (adjust) adjust(run_scene);
    ImpactRecord r = run_impact(run_scene, backend, options);
    out.particle_steps += static_cast<double>(r.steps) * static_cast<double>(r.grains);
    return r;
  }
};

// Tests 1 (two spheres) and 2 (sphere on a rigid plane): elastic normal impact against Hertz theory, one
// scene per material; `rebound` also checks that the grains part as fast as they met.
void hertz_test(const Context& cx, const std::string& test, const std::vector<std::string>& materials, bool rebound);
// Test 3: normal impact on a rigid plane, rebound/approach speed = e for every e, both normal laws.
void test3(const Context& cx);
// Test 5: oblique impact at constant v_n over ψ = v_t / (μ v_n); also appends each point to `curve`.
void test5(const Context& cx, std::vector<CurvePoint>& curve);
// Test 6: a spinning sphere hits a rigid plane normally.
void test6(const Context& cx);
// Test 7: two spheres head-on, spinning with opposite (a) and equal (b) spins.
void test7(const Context& cx);
// Every benchmark above, in the order `sandglass validate` prints them.
void run_all_benchmarks(const Context& cx, std::vector<CurvePoint>& curve);

}  // namespace sg::app::validation
