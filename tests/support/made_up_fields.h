// Time-averaged fields with chosen values in every cell, for the tests of what is read off them
// (field_measures.h, the study's statistics): each cell gets `grains` samples over kMadeUpSnapshots
// snapshots, all with the cell's values.
#pragma once

#include <functional>

#include "core/stats/fields.h"

namespace sg::test {

constexpr double kMadeUpSnapshots = 10;

struct MadeUpFields {
  std::function<double(int i, int k)> phi;       // solid fraction of cell (i, k)
  std::function<double(int i, int k)> vz;        // every grain's v_z there, m/s
  std::function<double(int i, int k)> contacts;  // contacts per grain
  std::function<double(int i, int k)> ff;        // free-falling share, the same for every ε
  double grains = 100;                           // grain-samples per cell
};

// Gravity (0, 0, −9.81) m/s², ε = 0.05, 0.1, 0.2.
FieldAccumulator made_up_fields(const FieldGrid& grid, const MadeUpFields& m);

}  // namespace sg::test
