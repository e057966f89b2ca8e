// `sandglass gui`: the interactive front end (library sandglass_gui: GLFW, Dear ImGui's GLFW and
// OpenGL 3 backends, the renderer of render/).
#pragma once

#include <string>

namespace sg::gui {

struct GuiOptions {
  std::string scene_path;        // empty: the embedded default scene
  std::string backend = "auto";  // cpu | cuda | auto
  int threads = 0;               // CPU threads (0: all cores)
  int width = 1280, height = 800;  // window, px
  int samples = 4;               // multisampling of the view, 1 … 16
  std::string script;            // commands run in order (gui_script.h); empty: none
};

// Exit code when there is no display or no OpenGL 4.5 window (the message names the headless commands).
constexpr int kExitNoDisplay = 4;

// Opens the window and runs until it is closed or the script quits. Returns the exit code: 0, 1 when
// a script command failed, kExitNoDisplay without a display. Scene errors throw sg::SceneError.
int run_gui(const GuiOptions& options);

}  // namespace sg::gui
