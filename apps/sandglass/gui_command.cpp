#include "apps/sandglass/gui_command.h"

#include <cstdio>
#include <stdexcept>

#include "apps/sandglass/render_args.h"
#include "core/io/atomic_file.h"
#ifdef SANDGLASS_WITH_GUI
#include "gui/gui.h"
#endif

namespace sg::app {

void add_gui_options(CLI::App& cmd, GuiArgs& a) {
  cmd.add_option("scene", a.scene, "Scene file (TOML); omit for the embedded default scene")->check(CLI::ExistingFile);
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--size", a.size, "Window size WxH in pixels (default 1280x800)");
  cmd.add_option("--samples", a.samples, "Multisampling of the view, 1 (none) … 16 (default 4)")
      ->check(CLI::Range(1, 16));
  CLI::Option* script = cmd.add_option("--script", a.script,
                                       "Commands to run, separated by ';' (docs/gui.md lists them)");
  cmd.add_option("--script-file", a.script_file, "The same commands from a file, one a line")
      ->check(CLI::ExistingFile)
      ->excludes(script);
}

int gui_command(const GuiArgs& a) {
#ifdef SANDGLASS_WITH_GUI
  gui::GuiOptions o;
  o.scene_path = a.scene;
  o.backend = a.backend;
  o.threads = a.threads;
  parse_size(a.size, o.width, o.height);
  if (o.width < kGuiMinWidth || o.height < kGuiMinHeight)
    throw std::invalid_argument("--size " + a.size + ": the window must be at least " + std::to_string(kGuiMinWidth) +
                                "x" + std::to_string(kGuiMinHeight) + " px (the panels take 390 px)");
  o.samples = a.samples;
  o.script = a.script;
  if (!a.script_file.empty()) {
    if (!sg::read_whole_file(a.script_file, o.script))
      throw std::runtime_error("--script-file " + a.script_file + ": cannot read it");
  }
  return gui::run_gui(o);
#else
  (void)a;
  std::fprintf(stderr,
               "error: this build of sandglass has no GUI (configure with libglfw3-dev installed).\n"
               "Use the headless commands: `sandglass run SCENE --frames DIR --every T`, `sandglass run SCENE --movie "
               "FILE.mp4`, `sandglass render SNAPSHOT.vtu -o FILE.png`.\n");
  return 4;
#endif
}

}  // namespace sg::app
