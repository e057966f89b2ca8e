#include "apps/sandglass/study_flags.h"

#include <stdexcept>

#include "core/io/text.h"

namespace sg::app {

std::vector<double> parse_heights(const std::string& list) {
  std::vector<double> out;
  for (const std::string& item : split_list(list)) {
    double v = 0;
    if (!finite_number(item, v) || !(v >= 0 && v <= 10))
      throw std::runtime_error("--profile-heights: \"" + item +
                               "\" is not a height; give heights above the outlet in units of D0 from 0 to 10, "
                               "e.g. 0,0.25,0.5,1");
    out.push_back(v);
  }
  if (out.empty()) throw std::runtime_error("--profile-heights: no heights; give e.g. 0,0.25,0.5,1 (units of D0)");
  return out;
}

std::uint64_t parse_seed(const std::string& t) {
  std::uint64_t seed = 0;
  if (!whole_number(t, 18, seed))
    throw std::runtime_error("--first-seed " + t + ": give a whole number from 0 to 999999999999999999");
  return seed;
}

}  // namespace sg::app
