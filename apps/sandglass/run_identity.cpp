#include "apps/sandglass/run_identity.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "core/io/atomic_file.h"
#include "core/io/json_text.h"

namespace sg::app {

std::string new_run_id() {
  std::random_device device;
  const std::uint64_t clock = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  std::uint64_t id = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  id ^= clock * 0x9e3779b97f4a7c15ULL ^ (static_cast<std::uint64_t>(::getpid()) << 17);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

FolderRun read_folder_run(const std::string& dir) {
  FolderRun f;
  f.file = dir + "/summary.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(f.file, ec)) return f;
  std::string text;
  if (!read_whole_file(f.file, text))
    throw std::runtime_error(f.file + ": cannot be read (" + std::strerror(errno) + ")");
  // Parsed without exceptions: a broken file is named here, with no library text.
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw std::runtime_error(f.file + ": not the JSON object of a run's summary (a broken or foreign file); "
                                      "move it away to resume from the checkpoint");
  f.present = true;
  const auto text_at = [&](const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  f.run_id = text_at("run_id"), f.status = text_at("status"), f.scene = text_at("scene");
  f.scene_file = text_at("scene_file");
  const auto t = j.find("simulated_time_s");
  if (t != j.end() && t->is_number()) f.simulated_time = t->get<double>();
  f.outputs_missing = j.contains("outputs_not_written");
  return f;
}

void refuse_other_run(const FolderRun& folder, const Checkpoint& c, const std::string& scene_name) {
  if (!folder.present) return;
  const bool other = !folder.run_id.empty() ? folder.run_id != c.recipe.run_id : folder.scene != scene_name;
  if (!other) return;
  const auto run = [](const std::string& scene, const std::string& file, const std::string& id) {
    return "scene " + scene + " (" + utf8_or_replaced(file) + ")" + (id.empty() ? "" : ", run " + id);
  };
  throw std::runtime_error(c.path + " is the checkpoint of another run than the outputs beside it: it holds " +
                           run(scene_name, c.recipe.scene_source, c.recipe.run_id) + ", " + folder.file + " " +
                           run(folder.scene, folder.scene_file, folder.run_id) +
                           "; resuming would overwrite that run's outputs. Resume the checkpoint in its own "
                           "folder, or start a new run from it with --from");
}

}  // namespace sg::app
