// For the tests of the PNG plots of tools/: whether they can run here, and the size of a PNG.
#pragma once

#include <string>
#include <utility>

namespace sg::test {

// Why the plots cannot be made and checked on this machine (no libstb-dev to decode them, or no
// matplotlib and numpy for /usr/bin/python3); empty if they can.
std::string cannot_plot();

// Width and height of the PNG at `path`, or {0, 0} if it does not decode (or without libstb-dev).
std::pair<int, int> png_size(const std::string& path);

}  // namespace sg::test
