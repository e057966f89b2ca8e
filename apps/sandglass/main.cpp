// sandglass: command-line entry point. `sandglass --help` lists the sub-commands: the rows of the table
// below, in its order (subcommand.h says what a row holds).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>
#include <vector>

#include "apps/sandglass/accuracy_command.h"
#include "apps/sandglass/bench_command.h"
#include "apps/sandglass/commands.h"
#include "apps/sandglass/ensemble_command.h"
#include "apps/sandglass/gui_command.h"
#include "apps/sandglass/render_command.h"
#include "apps/sandglass/subcommand.h"
#include "apps/sandglass/study_command.h"
#include "apps/sandglass/sweep_command.h"
#include "apps/sandglass/validate.h"
#include "core/io/text.h"
#include "core/scene/toml_reader.h"
#include "core/sim/health_monitor.h"
#include "core/sim/instability_output.h"
#include "core/version.h"

namespace {

using namespace sg::app;

std::vector<Subcommand> subcommands() {
  return {
      subcommand<RunArgs>("run", "Run a scene (the embedded default hopper if none is given)", add_run_options,
                          run_command),
      subcommand<RenderCommandArgs>("render", "Render a saved snapshot (.vtu) to a PNG", add_render_command_options,
                                    render_command),
      subcommand<BenchRenderArgs>("bench-render", "Frames per second of draw + readback for N synthetic grains",
                                  add_bench_render_options, bench_render_command),
      subcommand<CheckArgs>("check", "Validate a scene and print its derived quantities", add_check_options,
                            check_command),
      subcommand<DefaultSceneArgs>("default-scene",
                                   "Print the embedded default scene (a starting point); --all: with every key",
                                   add_default_scene_options, default_scene_command),
      subcommand<ValidateArgs>("validate",
                               "Run the Chung & Ooi (2011) impact benchmarks against their analytical values",
                               add_validate_options, validate_command),
      subcommand<BenchArgs>("bench", "Time the standard benchmark scenes, one row each", add_bench_options,
                            bench_command),
      subcommand<SweepArgs>("sweep", "One run per outlet width, then the Beverloo fit", add_sweep_options,
                            sweep_command),
      subcommand<StudyArgs>("study",
                            "Every (outlet, seed) pair as replicas of one run: mean ± standard error over seeds of "
                            "the flow rate and arch heights per outlet, profiles and fits",
                            add_study_options, study_command),
      subcommand<GuiArgs>("gui", "Open the interactive window (needs a display; see docs/gui.md)", add_gui_options,
                          gui_command),
      subcommand<AccuracyArgs>(
          "accuracy",
          "Run time against error: sweep dt / T_R, precision and skin on the impact benchmarks and a hopper",
          add_accuracy_options, accuracy_command),
      subcommand<EnsembleArgs>(
          "ensemble", "Flow rate as the mean over seeds, one run each, with its scatter; or --compare two ensembles",
          add_ensemble_options, ensemble_command),
  };
}

// Runs a parsed sub-command; what it throws becomes a message on stderr and the exit code: 2 for an
// invalid scene, sg::kExitUnstable for an unstable run, 1 for anything else.
int run_reporting_errors(const Subcommand& command) {
  try {
    return command.run();
  } catch (const sg::SceneError& e) {
    for (const auto& line : e.errors()) std::fprintf(stderr, "error: %s\n", sg::printable(line).c_str());
    return 2;
  } catch (const sg::InstabilityError& e) {
    std::fprintf(stderr, "error: unstable run stopped at %s\n", e.what());
    return sg::kExitUnstable;
  } catch (const sg::BlownUpError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return sg::kExitUnstable;
  } catch (const nlohmann::json::exception& e) {
    // Every JSON writer and reader catches its own (naming the file); this is the last guard, so that
    // no library text reaches the user.
    std::fprintf(stderr,
                 "error: a JSON file could not be written or read (JSON error %d): a bug of Sandglass, "
                 "please report it with the command line\n",
                 e.id);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", sg::printable(e.what()).c_str());  // no raw control bytes of a path
    return 1;
  }
}

// What was printed must have reached its destination: a full disk or /dev/full behind stdout is an
// error (exit 1), not a silent success.
int checked_output(int code) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "error: cannot write the standard output (%s)\n", std::strerror(errno));
    return code == 0 ? 1 : code;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Sandglass: DEM of granular discharge from hoppers and silos"};
  app.set_version_flag("--version", std::string("sandglass ") + sg::sandglass_version());
  app.require_subcommand(1);
  const std::vector<Subcommand> table = subcommands();
  std::vector<CLI::App*> parsed;
  for (const Subcommand& s : table) {
    parsed.push_back(app.add_subcommand(s.name, s.description));
    s.add_options(*parsed.back());
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return checked_output(app.exit(e));  // --help and --version print to stdout too
  }
  int code = 0;
  for (std::size_t k = 0; k < table.size(); ++k)
    if (*parsed[k]) code = run_reporting_errors(table[k]);
  return checked_output(code);
}
