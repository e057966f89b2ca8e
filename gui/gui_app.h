// The window of `sandglass gui` (internal to gui/): a column of Dear ImGui panels on the left, the
// renderer's view of the grains on the right. One thread: each frame polls input, runs the next script
// command, lets the SimulationRunner apply the queued commands and advance, draws the view, then the
// panels. The panels only queue commands (SimulationRunner::push) or change view settings.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gui/frame_rate.h"
#include "gui/glfw_window_context.h"
#include "gui/grain_picking.h"
#include "gui/gui.h"
#include "gui/gui_script.h"
#include "gui/scene_edits.h"
#include "gui/simulation_runner.h"
#include "gui/view_settings.h"
#include "render/frame_sink.h"
#include "render/gl/gl_renderer.h"
#include "render/scene_builder.h"

struct ImGuiContext;

namespace sg::gui {

constexpr int kPanelWidth = 390;  // px, the panel column at a UI scale of 1

constexpr int kMovieFps = 30;  // movie frames per second: one per drawn frame

class GuiApp {
 public:
  GuiApp(const GuiOptions& options, GlfwWindowContext& window, SceneSource source, const Scene& scene);
  ~GuiApp();
  int run();  // the frame loop; returns the exit code

 private:
  // [SECTION] frame (gui_app.cpp)
  void draw_view(int view_x, int view_width, int view_height);
  void handle_mouse(int view_x, int view_width, int view_height);
  void click(double window_x, double window_y);  // pick the grain under a window pixel
  void refresh_pick();                           // follow the picked grain's id after steps
  bool run_script_command();                     // false when the script must wait
  void take_screenshot(const std::string& path, int width, int height);
  void start_movie(const std::string& path);
  void stop_movie();
  void restart_with_edits();  // the scene panel's restart
  void set_overlay(const std::string& name, std::optional<bool> on);

  // [SECTION] panels (gui_panels.cpp)
  void draw_panels(int height);
  void run_panel();
  void scene_panel();
  void view_panel();
  void grain_panel();
  void plots_panel();
  void output_panel();

  GuiOptions options_;
  GlfwWindowContext& window_;
  std::unique_ptr<render::GlRenderer> renderer_;
  ImGuiContext* imgui_ = nullptr;
  SimulationRunner runner_;
  SceneSource source_;
  SceneEdits edits_;
  std::vector<std::string> edit_errors_;  // the loader's messages for the last refused edits
  ViewSettings view_;
  render::SceneGeometry geometry_;
  int geometry_generation_ = -1;
  render::Camera camera_;  // of the last drawn view
  int view_x_ = 0;         // left edge of the view in the window, px
  std::vector<GrainInstance> grains_;
  std::optional<int> picked_id_;
  GrainReport report_;

  std::vector<ScriptCommand> script_;
  std::size_t script_next_ = 0;
  int wait_frames_ = 0;
  std::string screenshot_path_ = "sandglass_gui.png", movie_path_ = "sandglass_gui.mp4";
  std::string pending_screenshot_;       // taken at the end of this frame
  bool screenshot_from_script_ = false;  // a failed one then ends the run with exit code 1
  std::string status_;                   // the last output message
  std::unique_ptr<render::FrameSink> movie_;
  long long movie_frames_ = 0;
  long long frames_ = 0;
  FrameRate rate_;                 // the run panel's frames/s and steps/s
  double ui_scale_ = 1;            // ui_scale() of the window, this frame
  int panel_width_ = kPanelWidth;  // px, kPanelWidth × ui_scale_
  bool quit_ = false;
  int exit_code_ = 0;
};

}  // namespace sg::gui
