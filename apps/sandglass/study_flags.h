// The list and number flags of `sandglass study` that CLI11 cannot check alone, parsed with messages
// that name the flag and say what it takes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sg::app {

// --profile-heights "0,0.25,0.5,1" → heights in units of D0, each in [0, 10].
std::vector<double> parse_heights(const std::string& list);
// --first-seed: a whole number from 0 to 10^18 − 1.
std::uint64_t parse_seed(const std::string& text);

}  // namespace sg::app
