// The hopper reference of `sandglass accuracy` kept on disk (reference.json beside accuracy.csv), so
// that a later sweep of the same configuration compares against it without running it again: on an
// H100 one reference seed at 0.02 T_R costs ~100 s, on a CPU core ~15 min.
#pragma once

#include <cstdint>
#include <string>

#include "core/sim/hopper_accuracy.h"

namespace sg {

// What a reference belongs to: a sweep may use a stored reference only when all of this matches.
struct HopperReferenceKey {
  std::string scene;              // the scene's name
  std::string scene_hash;         // FNV-1a 64 of the scene file's text (hex): any edit is another scene
  std::int64_t grains = 0;        // grains poured in
  double end_time = 0;            // simulated time of each run, s
  double settle_time = 0;         // s with the outlet closed
  std::uint64_t seed = 0;         // the first reference seed
};

// FNV-1a 64-bit hash of a text, as 16 hex digits.
std::string text_hash(const std::string& text);

// reference.json: the key, the reference's configuration (dt / T_R, skin, seeds, backend) and results.
std::string hopper_reference_json(const HopperAccuracyRun& ref, const HopperReferenceKey& key);

// Reads `path` (written by hopper_reference_json) and checks it against `expected`. Throws
// std::runtime_error naming the file and, for a mismatch, the key with both values.
HopperAccuracyRun read_hopper_reference(const std::string& path, const HopperReferenceKey& expected);

}  // namespace sg
