#include "apps/sandglass/study_checkpoints.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "core/version.h"

namespace sg::app {

namespace {
// The checkpoint's command: "study", "sweep", or "run" for one with no command line (a run's).
std::string command_of(const std::string& flags_text) {
  const std::string key = "command=";
  if (flags_text.rfind(key, 0) != 0) return "run";
  return flags_text.substr(key.size(), flags_text.find('\n') - key.size());
}
}  // namespace

std::string command_flags_text(const std::string& command, const CommandFlags& flags) {
  std::string text = "command=" + command + "\n";
  for (const auto& [key, value] : flags) text += key + "=" + value + "\n";
  return text;
}

const std::string& CommandResume::flag(const std::string& key) const {
  const auto at = flags.find(key);
  if (at == flags.end())
    throw std::runtime_error(checkpoint.path + ": the checkpoint's flags hold no " + key +
                             " (another build's?); start the command again");
  return at->second;
}

CommandResume read_command_checkpoint(const std::string& command, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("--resume " + dir + ": not a folder; give the " + command + "'s output folder (it holds " +
                             checkpoint_file_name() + ")");
  const std::string path = dir + "/" + checkpoint_file_name();
  if (!fs::exists(path, ec))
    throw std::runtime_error("--resume " + dir + ": no checkpoint (" + path + " is missing: the " + command +
                             " wrote none, or was killed before its first)");
  CommandResume r{read_checkpoint(path), {}};
  const std::string& text = r.checkpoint.recipe.run_flags;
  const std::string wrote = command_of(text);
  if (wrote != command)
    throw std::runtime_error("--resume " + dir + ": " + path + " is the checkpoint of a " + wrote +
                             "; continue it with sandglass " + wrote + " --resume " + dir);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // command=...
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos)
      throw std::runtime_error(path + ": the checkpoint's flags hold \"" + line + "\", which this build does not read");
    r.flags[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return r;
}

void add_resume_options(CLI::App& cmd, const std::string& command, bool& overwrite, std::string& resume,
                        std::string& checkpoint_every, std::vector<std::string>& given) {
  cmd.add_flag("--overwrite", overwrite,
               "Clear the outputs of an earlier run, study or sweep in the output folder first (without it they are "
               "refused)");
  cmd.add_option("--resume", resume,
                 "Continue the " + command + " in this output folder from its last checkpoint (checkpoint.sgc); its " +
                     "files equal those of the " + command + " uninterrupted");
  cmd.add_option("--checkpoint-every", checkpoint_every,
                 "Override output.checkpoint_every: simulated seconds (0.5), a wall-clock time (\"5 min\", \"90 s\") "
                 "or off");
  cmd.parse_complete_callback([&cmd, &given]() {
    given.clear();
    for (const CLI::Option* o : cmd.get_options())
      if (o->count() > 0) given.push_back(o->get_name());
  });
}

void refuse_changes_on_resume(const std::string& command, const std::vector<std::string>& given,
                              const std::string& scene) {
  for (const std::string& flag : given)
    if (flag != "--threads" && flag != "--checkpoint-every" && flag != "--resume")
      throw std::runtime_error((flag == "scene" ? "--resume " + scene : flag) + ": --resume continues the " + command +
                               " as it was started; only --threads and --checkpoint-every may be given (the "
                               "outputs stay in its folder; start a changed " +
                               command + " with another --out)");
}

void read_scene_text(const std::string& scene, std::string& text, std::string& source) {
  source = scene.empty() ? "<embedded hopper_default.toml>" : scene;
  if (scene.empty()) text = embedded_default_scene();
  else if (!read_whole_file(scene, text))
    throw SceneError({scene + ": cannot open the scene file (" + std::string(std::strerror(errno)) + ")"});
}

void backend_flags(const std::string& backend_name, std::string& backend, std::string& precision) {
  const bool cuda = backend_name.rfind("cuda-", 0) == 0;
  backend = cuda ? "cuda" : backend_name;
  if (cuda) precision = backend_name.substr(5);
}

CheckpointCadence command_cadence(const CheckpointCadence& scene, const std::string& text) {
  if (text.empty()) return scene;
  std::string why;
  const auto c = parse_checkpoint_cadence(text, why);
  if (!c) throw std::runtime_error("--checkpoint-every " + text + ": " + why);
  return *c;
}

CommandCheckpoints::CommandCheckpoints(const std::string& out, std::string scene_source, std::string scene_text,
                                       const CheckpointCadence& cadence, double wall_before)
    : cadence_(cadence),
      path_(out + "/" + checkpoint_file_name()),
      last_wall_(std::chrono::steady_clock::now()),
      started_(last_wall_),
      wall_before_(wall_before) {
  recipe_.build = sandglass_version();
  recipe_.scene_source = std::move(scene_source), recipe_.scene_text = std::move(scene_text);
}

void CommandCheckpoints::attach(Simulation& sim, std::vector<const RunOutput*> outputs, const std::string& flags) {
  sim_ = &sim;
  outputs_ = std::move(outputs);
  recipe_.run_flags = flags;
  if (!sim.backend().writes_checkpoints()) cadence_ = CheckpointCadence{0, 0};
  const double now = static_cast<double>(sim.steps()) * sim.scene().dt;
  if (cadence_.simulated > 0) next_simulated_ = (std::floor(now / cadence_.simulated + 1e-9) + 1) * cadence_.simulated;
}

void CommandCheckpoints::poll() {
  if (!sim_) return;
  const double now = static_cast<double>(sim_->steps()) * sim_->scene().dt;
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_wall_).count();
  const bool simulated_due = cadence_.simulated > 0 && now >= next_simulated_ - 0.5 * sim_->scene().dt;
  if (simulated_due) next_simulated_ = (std::floor(now / cadence_.simulated + 1e-9) + 1) * cadence_.simulated;
  if (simulated_due || (cadence_.wall > 0 && since >= cadence_.wall)) write(false);
}

void CommandCheckpoints::write(bool always) {
  if (!sim_ || !sim_->backend().writes_checkpoints() || (cadence_.never() && !always)) return;
  try {
    recipe_.wall_seconds = wall_seconds();
    write_checkpoint(path_, recipe_, *sim_, outputs_);
  } catch (const std::runtime_error& e) {
    // A full disk must not end a long study: it goes on, and the next checkpoint tries again.
    std::fprintf(stderr, "warning: checkpoint not written: %s\n", e.what());
  }
  last_wall_ = std::chrono::steady_clock::now();
}

std::string CommandCheckpoints::cadence() const {
  if (sim_ && !sim_->backend().writes_checkpoints())
    return "none: the " + sim_->backend().name() + " backend does not write checkpoints";
  return describe(cadence_);
}

double CommandCheckpoints::wall_seconds() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

}  // namespace sg::app
