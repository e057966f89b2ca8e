// Warnings for lengths and speeds outside what any laboratory hopper or silo has: a scene written in
// millimetres (diameter = 4, width = 160) loads, but describes grains 4 m across falling at 60 m/s.
// The bounds (docs/scenes.md, "Units and plausible sizes"):
//   grain diameter           10 µm … 0.5 m   (fine powders to the lumps of an ore bin)
//   hopper and silo lengths  up to 50 m      (industrial silos are tens of metres tall)
//   speeds                   up to 50 m/s    (free fall from about 130 m)
#pragma once

#include <toml++/toml.h>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

constexpr double kMinLabDiameter = 1e-5;  // m
constexpr double kMaxLabDiameter = 0.5;   // m
constexpr double kMaxLabLength = 50.0;    // m
constexpr double kMaxLabSpeed = 50.0;     // m/s

// One warning in `diag` per key of `doc` (as loaded into `s`) outside the bounds, at its line, naming
// the key and saying that lengths are in metres.
void warn_outside_lab_bounds(const toml::table& doc, const Scene& s, Diagnostics& diag);

}  // namespace sg
