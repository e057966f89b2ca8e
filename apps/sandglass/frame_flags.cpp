#include "apps/sandglass/frame_flags.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "apps/sandglass/render_args.h"
#include "render/scene_builder.h"
#ifdef SANDGLASS_WITH_MOVIE
#include "render/movie/movie_settings.h"
#endif

namespace sg::app {

namespace {

// --frames DIR: an existing folder, or one that can be made in its nearest existing parent.
std::string frames_folder_problem(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) return fs::is_directory(dir, ec) ? "" : "'" + dir + "' exists and is not a folder";
  fs::path parent = fs::path(dir).parent_path();
  while (!parent.empty() && !fs::exists(parent, ec)) parent = parent.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec) || ::access(parent.c_str(), W_OK | X_OK) != 0)
    return "cannot make the folder '" + dir + "': '" + parent.string() + "' is not a folder this user can write";
  return "";
}

}  // namespace

void refuse_bad_frame_flags(const RunArgs& a, const Scene& scene, const std::string& out) {
  if (a.frames.empty() && a.movie.empty()) return;
  const std::string flag = a.frames.empty() ? "--movie" : "--frames";
  if (scene.replicas.count > 0)
    throw std::runtime_error(flag + ": frames and movies draw one hopper; run a replica alone (without --replicas and "
                                    "[replicas], with its --seed) to film it");
#ifndef SANDGLASS_WITH_MOVIE
  if (!a.movie.empty())
    throw std::runtime_error("--movie: this build of Sandglass has no movie encoder (FFmpeg's development files were "
                             "not found at configure time; tools/bootstrap.sh installs them)");
#endif
  // The frame size as the run will draw it (--size auto fits the scene), and every view flag parsed.
  render::ViewOptions view;
  try {
    view = view_options(a.view, render::scene_geometry(scene));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (!a.frames.empty())
    if (const std::string p = frames_folder_problem(a.frames); !p.empty()) throw std::runtime_error("--frames: " + p);
#ifdef SANDGLASS_WITH_MOVIE
  if (a.movie.empty()) return;
  render::MovieSettings ms;
  ms.path = a.movie, ms.width = view.width, ms.height = view.height, ms.fps = a.fps;
  const std::filesystem::path folder = std::filesystem::path(a.movie).parent_path().lexically_normal();
  const bool in_out = !folder.empty() && folder == std::filesystem::path(out).lexically_normal();
  std::string all;
  for (const std::string& p : ms.validate())
    if (!(in_out && p.find("does not exist") != std::string::npos))  // the run makes its folder
      all += (all.empty() ? "" : "; ") + p;
  if (!all.empty())
    throw std::runtime_error("--movie " + a.movie + " at --size " + std::to_string(view.width) + "x" +
                             std::to_string(view.height) + ": " + all);
#endif
}

}  // namespace sg::app
