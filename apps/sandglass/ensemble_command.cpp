// `sandglass ensemble` (ensemble_command.h).
//
// Index
//  [SECTION] Files     a run's summary.json, ensemble.csv (read and written)
//  [SECTION] Maths     mean, scatter and standard error; the relative difference of two ensembles
//  [SECTION] Command   the options, the runs, --compare
#include "apps/sandglass/ensemble_command.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "apps/sandglass/child_runs.h"
#include "core/io/atomic_file.h"
#include "core/io/text.h"

namespace sg::app {

namespace {

constexpr const char* kHeader = "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s";

// One row of ensemble.csv: one run.
struct SeedRun {
  std::uint64_t seed = 0;
  double rate = 0;         // summary.json mean_flow_rate.kg_per_s, kg/s
  double block_error = 0;  // mean_flow_rate.uncertainty_kg_per_s: the run's block error, kg/s
  double wall = 0;         // wall_seconds, s
};

// ---------------------------------------------------------------------------------------------------
// [SECTION] Files
// ---------------------------------------------------------------------------------------------------

// The number at `key` of `object` (a part of `file` that `where` names, e.g. "mean_flow_rate.").
double number_at(const nlohmann::json& object, const std::string& key, const std::string& file,
                 const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw std::runtime_error(file + ": no " + where + key + " in it (a number)");
  if (!it->is_number())
    throw std::runtime_error(file + ": " + where + key + " is " + it->dump() + "; a number is allowed");
  return it->get<double>();
}

// Seed, rate, block error and wall time of the run of `seed`, from its summary.json.
SeedRun read_summary(const std::string& file, std::uint64_t seed) {
  const std::string of_run = "seed " + std::to_string(seed) + ": ";
  std::string text;
  if (!read_whole_file(file, text))
    throw std::runtime_error(of_run + "cannot read " + file + ": " + std::strerror(errno));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string why = e.what();  // "[json.exception.parse_error.101] parse error at line 3, column 1: …"
    if (const std::size_t p = why.find("] "); p != std::string::npos) why.erase(0, p + 2);
    throw std::runtime_error(of_run + file + ": " + why +
                             " (a summary.json is the JSON object `sandglass run` writes)");
  }
  if (!j.is_object())
    throw std::runtime_error(of_run + file + ": a JSON object is allowed (as `sandglass run` writes), not a " +
                             j.type_name());
  if (j.contains("groups") && j.contains("replicas"))
    throw std::runtime_error(of_run + file +
                             ": the summary of a run of replicas ([replicas] in the scene, or --replicas); an ensemble "
                             "runs the scene alone once per seed: leave them out, or use `sandglass run --replicas N`, "
                             "whose summary.json holds the mean over the replicas");
  const auto flow = j.find("mean_flow_rate");
  if (flow == j.end() || !flow->is_object())
    throw std::runtime_error(of_run + file + ": no mean_flow_rate object in it (as `sandglass run` writes)");
  const auto valid = flow->find("valid");
  if (valid == flow->end() || !valid->is_boolean())
    throw std::runtime_error(of_run + file + ": mean_flow_rate.valid is missing; true or false is allowed");
  if (!valid->get<bool>()) {
    const auto note = flow->find("note");
    throw std::runtime_error(of_run + "no valid flow rate in " + file +
                             (note != flow->end() && note->is_string() ? " (" + note->get<std::string>() + ")" : ""));
  }
  const auto s = j.find("seed");
  if (s == j.end() || !s->is_number_unsigned())
    throw std::runtime_error(of_run + file + ": seed is " + (s == j.end() ? "missing" : s->dump()) +
                             "; a whole number is allowed");
  SeedRun r;
  r.seed = s->get<std::uint64_t>();
  r.rate = number_at(*flow, "kg_per_s", of_run + file, "mean_flow_rate.");
  r.block_error = number_at(*flow, "uncertainty_kg_per_s", of_run + file, "mean_flow_rate.");
  r.wall = number_at(j, "wall_seconds", of_run + file, "");
  return r;
}

// The shortest text that reads back as the same double (summary.json's own digits).
std::string exact(double v) { return nlohmann::json(v).dump(); }

std::string ensemble_csv(const std::vector<SeedRun>& rows) {
  std::string csv = std::string(kHeader) + "\n";
  for (const SeedRun& r : rows)
    csv += std::to_string(r.seed) + "," + exact(r.rate) + "," + exact(r.block_error) + "," + exact(r.wall) + "\n";
  return csv;
}

std::vector<SeedRun> read_ensemble_csv(const std::string& file) {
  std::string text;
  if (!read_whole_file(file, text)) throw std::runtime_error(file + ": cannot be read (" + std::strerror(errno) + ")");
  const std::string allowed = std::string("; each row is ") + kHeader +
                              ": a whole number, then three finite numbers, separated by commas";
  std::vector<SeedRun> rows;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = file + ":" + std::to_string(number) + ": ";
    if (number == 1) {
      if (line != kHeader)
        throw std::runtime_error(at + "the header is \"" + line +
                                 "\"; an ensemble.csv (as `sandglass ensemble` writes it) "
                                 "starts with the line " +
                                 kHeader);
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;  // a blank line
    std::vector<std::string> fields;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
    if (line.back() == ',') fields.emplace_back();
    if (fields.size() != 4) throw std::runtime_error(at + std::to_string(fields.size()) + " fields" + allowed);
    SeedRun r;
    if (!whole_number(fields[0], 19, r.seed))
      throw std::runtime_error(at + "seed \"" + fields[0] + "\" is not a whole number" + allowed);
    const char* names[] = {"flow_rate_kg_s", "block_uncertainty_kg_s", "wall_s"};
    double* values[] = {&r.rate, &r.block_error, &r.wall};
    for (int k = 0; k < 3; ++k)
      if (!finite_number(fields[k + 1], *values[k]))
        throw std::runtime_error(at + names[k] + " \"" + fields[k + 1] + "\" is not a finite number" + allowed);
    rows.push_back(r);
  }
  if (number == 0) throw std::runtime_error(file + ": empty; an ensemble.csv starts with the line " + kHeader);
  if (rows.empty()) throw std::runtime_error(file + ": no rows, only the header");
  return rows;
}

// `contents` to `path` through an AtomicFile, readable by everyone (644) whatever the umask.
void write_shared_file(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream() << contents;
  if (::chmod(file.temp_path().c_str(), 0644) != 0)
    throw std::runtime_error("cannot make '" + file.temp_path() + "' readable: " + std::strerror(errno));
  file.commit();
}

// ---------------------------------------------------------------------------------------------------
// [SECTION] Maths
// ---------------------------------------------------------------------------------------------------

struct Stats {
  std::size_t n = 0;
  double mean = 0;            // kg/s
  double scatter = 0;         // standard deviation of one run (n − 1 in the denominator), kg/s; 0 for one run
  double standard_error = 0;  // of the mean: scatter / √n, kg/s; 0 for one run
};

Stats stats_of(const std::vector<SeedRun>& rows) {
  Stats s;
  s.n = rows.size();
  for (const SeedRun& r : rows) s.mean += r.rate;
  s.mean /= static_cast<double>(s.n);
  double squares = 0;
  for (const SeedRun& r : rows) squares += (r.rate - s.mean) * (r.rate - s.mean);
  if (s.n > 1) {
    s.scatter = std::sqrt(squares / static_cast<double>(s.n - 1));
    s.standard_error = s.scatter / std::sqrt(static_cast<double>(s.n));
  }
  return s;
}

// ensemble.txt: the command, one line per seed, the mean with its standard error and one run's scatter.
std::string ensemble_report(const std::string& run_line, const std::vector<SeedRun>& rows) {
  std::string text = "run          " + run_line + "\n";
  for (const SeedRun& r : rows)
    text += printf_string("seed %-7s %.6g ± %.2g kg/s (block error), %.1f s wall\n", std::to_string(r.seed).c_str(),
                          r.rate, r.block_error, r.wall);
  const Stats s = stats_of(rows);
  const std::string share = s.mean != 0 ? printf_string(" = %.1f %%", 100 * s.scatter / s.mean) : "";
  text += printf_string(
      "ensemble     %.6g ± %.2g kg/s (mean ± standard error of %zu seeds; one run scatters by %.2g kg/s%s)\n", s.mean,
      s.standard_error, s.n, s.scatter, share.c_str());
  return text;
}

// (B − A) / A = b / a − 1 with the standard errors e_a, e_b of both means propagated to first order:
// √((e_b / a)² + (b e_a / a²)²).
std::string compare_report(const std::string& a_file, const std::string& b_file) {
  const Stats a = stats_of(read_ensemble_csv(a_file)), b = stats_of(read_ensemble_csv(b_file));
  if (a.n < 2 || b.n < 2)
    throw std::runtime_error(
        printf_string("%s has %zu seeds, %s %zu: each ensemble needs at least 2 seeds for a standard error",
                      a_file.c_str(), a.n, b_file.c_str(), b.n));
  if (!(a.mean > 0))
    throw std::runtime_error(printf_string("%s: the mean rate is %.8g kg/s; a relative difference needs a mean > 0",
                                           a_file.c_str(), a.mean));
  const double d = b.mean / a.mean - 1;
  const double e = std::hypot(b.standard_error / a.mean, b.mean * a.standard_error / (a.mean * a.mean));
  std::string text = printf_string("A            %s: %.6g ± %.2g kg/s (%zu seeds)\n", a_file.c_str(), a.mean,
                                   a.standard_error, a.n);
  text += printf_string("B            %s: %.6g ± %.2g kg/s (%zu seeds)\n", b_file.c_str(), b.mean, b.standard_error,
                        b.n);
  if (e > 0)
    text += printf_string("difference   (B - A) / A = %+.2f %% ± %.2f %% (%.1f standard errors)\n", 100 * d, 100 * e,
                          d / e);
  else
    text +=
        printf_string("difference   (B - A) / A = %+.2f %% (no standard error: every seed gave the same rate; does the "
                      "scene have any randomness?)\n",
                      100 * d);
  return text;
}

// ---------------------------------------------------------------------------------------------------
// [SECTION] Command
// ---------------------------------------------------------------------------------------------------

std::uint64_t count_option(const std::string& flag, const std::string& text) {
  std::uint64_t v = 0;
  if (!whole_number(text, 15, v)) throw std::runtime_error(flag + " " + text + ": give a whole number");
  return v;
}

}  // namespace

void add_ensemble_options(CLI::App& cmd, EnsembleArgs& a) {
  CLI::Option* seeds = cmd.add_option("--seeds", a.seeds, "Runs, one per seed (default 4, at least 2)")->type_name("N");
  CLI::Option* first =
      cmd.add_option("--first-seed", a.first_seed, "The first seed (default 1): seeds S, S+1, ...")->type_name("S");
  CLI::Option* jobs = cmd.add_option("--jobs", a.jobs, "Runs at a time (default 1)")->type_name("J");
  CLI::Option* out = cmd.add_option("--out", a.out,
                                    "Output folder: seed-S/ and seed-S.log per run, ensemble.csv, ensemble.txt")
                         ->type_name("DIR");
  cmd.add_option("--compare", a.compare,
                 "A/ensemble.csv B/ensemble.csv: print (B - A) / A and its standard error instead")
      ->type_name("CSV")
      ->excludes(seeds)
      ->excludes(first)
      ->excludes(jobs)
      ->excludes(out);
  // Before `--` only the options above. Left to itself, CLI11 reports a mistyped one as if the run's
  // arguments were the unexpected ones: keep it aside and name it. (CLI11 keeps the `--` among the
  // extras; its ExtrasError joins them in reverse.)
  cmd.allow_extras();
  cmd.parse_complete_callback([&cmd] {
    std::vector<std::string> extras;
    for (const std::string& e : cmd.remaining())
      if (e != "--") extras.insert(extras.begin(), e);
    if (!extras.empty()) throw CLI::ExtrasError(cmd.get_name(), extras);
  });
  cmd.add_option("run-args", a.run_args,
                 "After --: the arguments of each `sandglass run` (scene, --backend, --time, ...), to which "
                 "--seed S --no-snapshots --overwrite --out DIR/seed-S are added");
}

int ensemble_command(const EnsembleArgs& a) {
  if (!a.compare.empty()) {
    if (a.compare.size() != 2) throw std::runtime_error("--compare needs two ensemble.csv files");
    if (!a.run_args.empty())
      throw std::runtime_error("--compare runs nothing: no run arguments (after --) are allowed");
    std::fputs(compare_report(a.compare[0], a.compare[1]).c_str(), stdout);
    return 0;
  }
  const std::uint64_t seeds = count_option("--seeds", a.seeds), first = count_option("--first-seed", a.first_seed),
                      jobs = count_option("--jobs", a.jobs);
  if (seeds < 2)
    throw std::runtime_error("--seeds " + std::to_string(seeds) + ": give at least 2 (one seed has no scatter)");
  if (jobs < 1) throw std::runtime_error("--jobs 0: give at least 1");
  if (a.out.empty()) throw std::runtime_error("--out DIR is required");
  ensure_directory(a.out);

  std::vector<ChildRun> runs;
  for (std::uint64_t s = first; s < first + seeds; ++s) {
    const std::string seed = std::to_string(s), dir = a.out + "/seed-" + seed;
    ChildRun run{"seed " + seed, {"run"}, dir + ".log"};
    run.args.insert(run.args.end(), a.run_args.begin(), a.run_args.end());
    run.args.insert(run.args.end(), {"--seed", seed, "--no-snapshots", "--overwrite", "--out", dir});
    runs.push_back(std::move(run));
  }
  run_children(runs, static_cast<std::size_t>(jobs));

  std::vector<SeedRun> rows;
  for (std::uint64_t s = first; s < first + seeds; ++s)
    rows.push_back(read_summary(a.out + "/seed-" + std::to_string(s) + "/summary.json", s));
  write_shared_file(a.out + "/ensemble.csv", ensemble_csv(rows));
  std::string command = "sandglass run";
  for (const std::string& arg : a.run_args) command += " " + arg;
  const std::string report = ensemble_report(command + " (seeds " + std::to_string(first) + " … " +
                                                 std::to_string(first + seeds - 1) + ")",
                                             rows);
  write_shared_file(a.out + "/ensemble.txt", report);
  std::fputs(report.c_str(), stdout);
  return 0;
}

}  // namespace sg::app
