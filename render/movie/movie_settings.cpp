#include "render/movie/movie_settings.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace sg::render {

namespace fs = std::filesystem;

namespace {

constexpr int kMinSide = 16;    // pixels; smaller frames are no use for a movie of grains
constexpr int kMaxSide = 8192;  // pixels; beyond 8K no H.264 level applies
constexpr int kMaxFps = 240;    // common players drop frames above this

bool ends_with_mp4(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mp4";
}

std::string side_problem(const char* name, int value) {
  if (value < kMinSide || value > kMaxSide)
    return std::string(name) + " = " + std::to_string(value) + " pixels: must be from " + std::to_string(kMinSide) +
           " to " + std::to_string(kMaxSide);
  if (value % 2 != 0)
    return std::string(name) + " = " + std::to_string(value) +
           " pixels is odd: H.264 in yuv420p stores colour at half resolution and needs even sizes; "
           "render at " + std::to_string(value - 1) + " or " + std::to_string(value + 1);
  return {};
}

}  // namespace

const std::vector<std::string>& x264_presets() {
  static const std::vector<std::string> presets = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                                   "medium",    "slow",      "slower",   "veryslow", "placebo"};
  return presets;
}

std::string movie_path_problem(const std::string& path) {
  if (path.empty()) return "the movie path is empty; give a file name ending in .mp4";
  if (!ends_with_mp4(path)) return "'" + path + "' must end in .mp4 (the movie is an MP4 file)";
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "'" + path + "' is a directory; give a file name ending in .mp4";
  return {};
}

std::string fps_problem(int fps) {
  if (fps < 1 || fps > kMaxFps)
    return std::to_string(fps) + " frames per second: must be a whole number from 1 to " + std::to_string(kMaxFps);
  return {};
}

std::vector<std::string> MovieSettings::validate() const {
  std::vector<std::string> problems;
  auto add = [&](const std::string& problem) {
    if (!problem.empty()) problems.push_back(problem);
  };
  add(movie_path_problem(path));
  if (!path.empty()) {
    const fs::path folder = fs::path(path).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::is_directory(folder, ec))
      add("the folder '" + folder.string() + "' of movie '" + path + "' does not exist");
  }
  add(side_problem("width", width));
  add(side_problem("height", height));
  if (const std::string p = fps_problem(fps); !p.empty()) add("fps: " + p);
  if (crf < 0 || crf > 51) add("crf = " + std::to_string(crf) + ": must be from 0 (lossless) to 51 (smallest)");
  const auto& presets = x264_presets();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end()) {
    std::string list;
    for (const auto& p : presets) list += (list.empty() ? "" : ", ") + p;
    add("preset = '" + preset + "': must be one of " + list);
  }
  if (threads < 0 || threads > 256) add("threads = " + std::to_string(threads) + ": must be from 0 (automatic) to 256");
  if (queue_frames < 1 || queue_frames > 256)
    add("queue_frames = " + std::to_string(queue_frames) + ": must be from 1 to 256");
  return problems;
}

}  // namespace sg::render
