#include "apps/sandglass/output_folder.h"

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/io/folder_lock.h"
#include "core/sim/checkpoint.h"

namespace sg::app {

namespace fs = std::filesystem;

namespace {
// What `sandglass run` writes into its folder (docs/checkpoints.md, "What an interrupted run leaves").
bool is_run_output(const std::string& name) {
  static const char* const kFiles[] = {
      "summary.json",  "timeseries.csv",          "particles_final.csv", "fields.csv",   "arch.csv",  "centerline.csv",
      "snapshots.pvd", "particles_last_good.csv", "instability.json",    "replicas.csv", "snapshots", "checkpoint.sgc"};
  for (const char* f : kFiles)
    if (name == f) return true;
  return name.rfind("replica_", 0) == 0 && name.size() == 11 &&
         name.find_first_not_of("0123456789", 8) == std::string::npos;
}
}  // namespace

std::vector<std::string> earlier_run_outputs(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (is_run_output(e.path().filename().string())) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

int remove_stale_temporaries(const std::string& dir) {
  namespace fs = std::filesystem;
  int removed = 0;
  auto sweep = [&removed](const fs::path& folder) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
      const std::string name = e.path().filename().string();
      const std::size_t at = name.rfind(".tmp.");
      if (at == std::string::npos || !e.is_regular_file(ec)) continue;
      const std::string pid = name.substr(at + 5);
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      const long p = std::stol(pid);
      if (p != ::getpid() && ::kill(static_cast<pid_t>(p), 0) == 0) continue;  // a live writer's
      if (fs::remove(e.path(), ec)) ++removed;
    }
  };
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  sweep(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) || (name != "snapshots" && name.rfind("replica_", 0) != 0)) continue;
    sweep(e.path());
    if (fs::is_directory(e.path() / "snapshots", ec)) sweep(e.path() / "snapshots");
  }
  return removed;
}

void prepare_output_folder(const std::string& dir, bool overwrite, bool resuming) {
  if (const int n = remove_stale_temporaries(dir))
    std::fprintf(stderr, "note: removed %d temporary file%s a killed run left in %s\n", n, n == 1 ? "" : "s",
                 dir.c_str());
  if (resuming) return;
  const std::vector<std::string> earlier = earlier_run_outputs(dir);
  if (earlier.empty()) return;
  if (!overwrite) {
    std::string names;
    for (std::size_t i = 0; i < earlier.size() && i < 6; ++i) names += (i ? ", " : "") + earlier[i];
    if (earlier.size() > 6) names += ", ...";
    throw std::runtime_error("the output folder " + dir + " holds the outputs of an earlier run (" + names +
                             "): give --overwrite to clear them first, --resume " + dir +
                             " to continue that run, or another --out");
  }
  for (const std::string& name : earlier) {
    std::error_code ec;
    fs::remove_all(fs::path(dir) / name, ec);
    if (ec) throw std::runtime_error("--overwrite: cannot remove " + dir + "/" + name + ": " + ec.message());
  }
}

}  // namespace sg::app
