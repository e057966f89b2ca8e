// CLI11 checks shared by the sub-commands' options.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace sg::app {

// A number > 0. CLI11's PositiveNumber reports "not in range 0.000000 to 1.797…e+308"; this names the rule.
inline const CLI::Validator kPositive(
    [](std::string& text) -> std::string {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v)) return "must be a number > 0, got '" + text + "'";
      if (!(v > 0) || !std::isfinite(v)) return "must be a finite number > 0, got " + text;
      return {};
    },
    "> 0");

}  // namespace sg::app
