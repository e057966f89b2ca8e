// How often a run writes its checkpoint (core/sim/checkpoint.h): every so much simulated time, every
// so much wall-clock time, or only when interrupted. The scene's output.checkpoint_every and the
// CLI's --checkpoint-every take the same text.
#pragma once

#include <optional>
#include <string>

namespace sg {

struct CheckpointCadence {
  double simulated = 0;  // s of simulated time between checkpoints (0: not by simulated time)
  double wall = 300;     // s of wall-clock time between checkpoints (0: not by wall time)
  bool never() const { return simulated <= 0 && wall <= 0; }
};

// What the text means: "0.05" (simulated seconds), "90 s", "5 min", "2 h" (wall clock; "s wall" is
// accepted too), or "off" or 0 (only when interrupted). Returns nullopt, with the reason in `why`,
// for anything else (a negative or non-finite value, an unknown unit).
std::optional<CheckpointCadence> parse_checkpoint_cadence(const std::string& text, std::string& why);

// The cadence as a user would write it back ("5 min wall", "0.05 s simulated", "off").
std::string describe(const CheckpointCadence& c);

}  // namespace sg
