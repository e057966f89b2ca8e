#include "apps/sandglass/output_folder.h"

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/io/text.h"
#include "core/sim/checkpoint.h"

namespace sg::app {

namespace fs = std::filesystem;

namespace {

// The output's names, each with the commands that write it (docs/outputs.md).
struct OutputName {
  const char* name;
  bool run, study, sweep;
};
constexpr OutputName kOutputs[] = {
    {"summary.json", true, false, false},
    {"timeseries.csv", true, false, false},
    {"particles_final.csv", true, false, false},
    {"fields.csv", true, false, false},
    {"arch.csv", true, false, false},
    {"snapshots.pvd", true, false, false},
    {"snapshots", true, false, false},
    {"particles_last_good.csv", true, false, false},
    {"instability.json", true, false, false},
    {"centerline.csv", true, true, false},
    {"replicas.csv", true, true, false},
    {"study.md", false, true, false},
    {"study.csv", false, true, false},
    {"study.json", false, true, false},
    {"profiles.csv", false, true, false},
    {"sweep.csv", false, false, true},
    {"beverloo.csv", false, false, true},
    {"beverloo.json", false, false, true},
    {"checkpoint.sgc", true, true, true},
};

// "replica_007": a replica's folder of a replicas run.
bool is_replica_folder(const std::string& name) {
  return name.rfind("replica_", 0) == 0 && name.size() == 11 &&
         name.find_first_not_of("0123456789", 8) == std::string::npos;
}

// "outlet_6d", "outlet_2.5d": an outlet's folder of a study or a sweep (study_geometry.h, outlet_label).
bool is_outlet_folder(const std::string& name) {
  double width = 0;
  return name.rfind("outlet_", 0) == 0 && name.size() > 8 && name.back() == 'd' &&
         finite_number(name.substr(7, name.size() - 8), width);
}

bool is_output(const std::string& name) {
  for (const OutputName& o : kOutputs)
    if (name == o.name) return true;
  return is_replica_folder(name) || is_outlet_folder(name);
}

// A study's outlet folder holds a folder per seed (seed_N/); a sweep's holds one run's files.
bool holds_seed_folders(const fs::path& outlet) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(outlet, ec))
    if (e.path().filename().string().rfind("seed_", 0) == 0) return true;
  return false;
}

}  // namespace

std::vector<std::string> earlier_outputs(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (is_output(e.path().filename().string())) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string earlier_command(const std::string& dir, const std::vector<std::string>& outputs) {
  bool run = false, study = false, sweep = false;
  for (const std::string& name : outputs) {
    for (const OutputName& o : kOutputs)
      if (name == o.name && o.run + o.study + o.sweep == 1) run |= o.run, study |= o.study, sweep |= o.sweep;
    run |= is_replica_folder(name);
    if (is_outlet_folder(name)) (holds_seed_folders(fs::path(dir) / name) ? study : sweep) = true;
  }
  std::string found;
  for (const auto& [yes, name] : {std::pair{run, "run"}, std::pair{study, "study"}, std::pair{sweep, "sweep"}})
    if (yes) found += (found.empty() ? "" : " and ") + std::string(name);
  return found.empty() ? "command" : found;
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  // `depth`: how many levels of folders below `folder` are swept too.
  auto sweep = [&removed](const fs::path& folder, int depth, auto& self) -> void {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
      const std::string name = e.path().filename().string();
      if (depth > 0 && e.is_directory(ec)) self(e.path(), depth - 1, self);
      const std::size_t at = name.rfind(".tmp.");
      if (at == std::string::npos || !e.is_regular_file(ec)) continue;
      const std::string pid = name.substr(at + 5);
      if (pid.empty() || pid.size() > 18 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      const long p = std::stol(pid);
      if (p != ::getpid() && ::kill(static_cast<pid_t>(p), 0) == 0) continue;  // a live writer's
      if (fs::remove(e.path(), ec)) ++removed;
    }
  };
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  sweep(dir, 0, sweep);
  // The output folders, and theirs: replica_NNN/snapshots/, outlet_*/seed_N/.
  for (const std::string& name : earlier_outputs(dir))
    if (fs::is_directory(fs::path(dir) / name, ec)) sweep(fs::path(dir) / name, 2, sweep);
  return removed;
}

void prepare_output_folder(const std::string& dir, const std::string& command, bool overwrite, bool resuming) {
  if (const int n = remove_stale_temporaries(dir))
    std::fprintf(stderr, "note: removed %d temporary file%s a killed command left in %s\n", n, n == 1 ? "" : "s",
                 dir.c_str());
  if (resuming) return;
  const std::vector<std::string> earlier = earlier_outputs(dir);
  if (earlier.empty()) return;
  if (!overwrite) {
    std::string names;
    for (std::size_t i = 0; i < earlier.size() && i < 6; ++i) names += (i ? ", " : "") + earlier[i];
    if (earlier.size() > 6) names += ", ...";
    const std::string wrote = earlier_command(dir, earlier);
    const std::string resume = wrote == command ? "--resume " + dir + " to continue that " + command
                               : wrote == "run" || wrote == "study" || wrote == "sweep"
                                   ? "sandglass " + wrote + " --resume " + dir + " to continue that " + wrote
                                   : "--resume " + dir + " with the command that wrote them to continue it";
    throw std::runtime_error("the output folder " + dir + " holds the outputs of an earlier " + wrote + " (" + names +
                             "): give --overwrite to clear them first, " + resume + ", or another --out");
  }
  for (const std::string& name : earlier) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw std::runtime_error("--overwrite: cannot remove " + dir + "/" + name + ": " + ec.message());
  }
}

}  // namespace sg::app
