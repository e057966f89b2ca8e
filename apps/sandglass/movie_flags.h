// CLI11 checks for the movie flags of `sandglass run`: `--movie FILE.mp4` and `--fps N` (a whole number
// from 1 to 240). They reuse the movie settings' own checks (render/movie/movie_settings.h), so the
// command line and the encoder refuse the same values with the same words, e.g.
//   --movie: 'out.avi' must end in .mp4 (the movie is an MP4 file)
// Usage:  run_cmd->add_option("--movie", path, "...")->check(sg::app::movie_path_check());
//         run_cmd->add_option("--fps", fps, "...")->check(sg::app::fps_check());
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "render/movie/movie_settings.h"

namespace sg::app {

inline CLI::Validator movie_path_check() {
  return CLI::Validator([](std::string& value) { return render::movie_path_problem(value); }, "FILE.mp4");
}

inline CLI::Validator fps_check() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        std::size_t used = 0;
        int fps = 0;
        try {
          fps = std::stoi(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != value.size()) return "'" + value + "' is not a whole number of frames per second";
        return render::fps_problem(fps);
      },
      "INT in [1 - 240]");
}

}  // namespace sg::app
