// `sandglass gui`'s entry (run_gui) and the script's commands, each mapped onto what a user's panel
// click or mouse gesture does.
#include <cstdio>
#include <stdexcept>

#include "core/scene/replicas.h"
#include "gui/gui_app.h"

namespace sg::gui {

bool GuiApp::run_script_command() {
  const ScriptCommand& c = script_[script_next_++];
  const std::string& verb = c.verb;
  const auto number = [&c](std::size_t k) { return c.numbers.at(k); };
  try {
    if (verb == "open" || verb == "close") runner_.push(SetOutletOpen{verb == "open"});
    else if (verb == "play" && c.numbers.empty()) runner_.push(Play{});
    else if (verb == "play") runner_.push(RunSteps{std::uint64_t(number(0))});
    else if (verb == "pause") runner_.push(Pause{});
    else if (verb == "step") runner_.push(RunSteps{1});
    else if (verb == "reset") runner_.push(Reset{});
    else if (verb == "restart") restart_with_edits();
    else if (verb == "speed") runner_.push(SetStepsPerFrame{int(number(0))});
    else if (verb == "recycling") runner_.push(SetRecycling{c.words[0] == "on"});
    else if (verb == "toggle") set_overlay(c.words[0], std::nullopt);
    else if (verb == "set") set_overlay(c.words[0], c.words[1] == "on");
    else if (verb == "edit") {
      const std::string& key = c.words[0];
      if (key == "outlet_width") edits_.outlet_width = number(0);
      else if (key == "friction") edits_.friction = number(0);
      else if (key == "restitution") edits_.restitution = number(0);
      else if (key == "dt_fraction") edits_.dt_fraction = number(0);
      else edits_.grain_count = static_cast<long long>(number(0));
    } else if (verb == "click") click(number(0), number(1));
    else if (verb == "click-grain") {
      const ParticleView v = runner_.simulation().backend().host_view();
      std::size_t i = 0;
      while (i < v.count && v.id[i] != int(number(0))) ++i;
      if (i == v.count) throw std::invalid_argument("no grain has id " + c.words[0]);
      const glm::dvec3 p = camera_.to_pixel({v.x[i], v.y[i], v.z[i]});
      click(p.x + view_x_, p.y);
    } else if (verb == "zoom") view_.zoom = std::clamp(view_.zoom * number(0), 0.05, 100.0);
    else if (verb == "pan") view_.drag(number(0), number(1), false);
    else if (verb == "orbit") view_.orbit = true, view_.drag(-number(0) / 0.4, number(1) / 0.4, true);
    else if (verb == "camera-reset") view_.reset_camera();
    else if (verb == "frames") wait_frames_ = int(number(0));
    else if (verb == "screenshot") pending_screenshot_ = c.words[0], screenshot_from_script_ = true;
    else if (verb == "movie" && c.words[0] == "stop") stop_movie();
    else if (verb == "movie") movie_path_ = c.words[0], start_movie(c.words[0]);
    else if (verb == "quit") quit_ = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: --script command %zu \"%s\": %s\n", script_next_, c.text().c_str(), e.what());
    exit_code_ = 1;
    quit_ = true;
  }
  // Commands that take frames make the script wait: steps (owed steps), frames, a screenshot.
  const bool waits = verb == "play" || verb == "step" || verb == "frames" || verb == "screenshot" || verb == "reset" ||
                     verb == "restart" || verb == "open" || verb == "close";
  return !waits;
}

int run_gui(const GuiOptions& options) {
  // Parse the script and load the scene before opening a window: their errors need no display.
  parse_script(options.script);
  SceneSource source = read_scene_source(options.scene_path);
  const LoadedScene loaded = load_scene_string(source.text, source.name);
  for (const auto& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (const std::string w = replicas_ignored(loaded.scene, "gui"); !w.empty())
    std::fprintf(stderr, "warning: %s\n", w.c_str());

  const auto no_display = [](const std::string& why) {
    std::fprintf(stderr,
                 "error: sandglass gui needs a display with OpenGL 4.5: %s.\n"
                 "Without one, use the headless commands: `sandglass run SCENE --frames DIR --every T` (PNG frames),\n"
                 "`sandglass run SCENE --movie FILE.mp4` (a movie) and `sandglass render SNAPSHOT.vtu -o FILE.png`.\n",
                 why.c_str());
    return kExitNoDisplay;
  };
  if (const std::string why = missing_display_reason(); !why.empty()) return no_display(why);
  std::unique_ptr<GlfwWindowContext> window;
  try {
    window = std::make_unique<GlfwWindowContext>(options.width, options.height, "Sandglass — " + loaded.scene.name);
  } catch (const NoDisplayError& e) {
    return no_display(e.what());
  }
  GuiApp app(options, *window, std::move(source), loaded.scene);
  return app.run();
}

}  // namespace sg::gui
