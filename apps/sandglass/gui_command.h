// `sandglass gui [SCENE.toml]`: the interactive window (gui/). Without a display it says so, names the
// headless commands and exits with code 4.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace sg::app {

struct GuiArgs {
  std::string scene;  // empty: the embedded default scene
  std::string backend = "auto";
  int threads = 0;
  std::string size = "1280x800";  // window, WxH px
  int samples = 4;
  std::string script;       // --script "cmd; cmd; …"
  std::string script_file;  // --script-file FILE (the same commands, one a line)
};

constexpr int kGuiMinWidth = 640, kGuiMinHeight = 400;  // px: the panels take 390 px

void add_gui_options(CLI::App& cmd, GuiArgs& args);
int gui_command(const GuiArgs& args);

}  // namespace sg::app
