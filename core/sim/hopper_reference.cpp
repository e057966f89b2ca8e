#include "core/sim/hopper_reference.h"

#include "core/io/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sg {

namespace {

// JSON has no NaN: a missing scatter or arch is null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double number_or_nan(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::string show(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

}  // namespace

std::string text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string hopper_reference_json(const HopperAccuracyRun& ref, const HopperReferenceKey& key) {
  nlohmann::ordered_json j;
  j["what"] = "sandglass accuracy: hopper reference";
  j["key"] = {{"scene", key.scene}, {"scene_hash", key.scene_hash}, {"grains", key.grains},
              {"end_time_s", key.end_time}, {"settle_time_s", key.settle_time}, {"seed", key.seed}};
  j["sandglass_version"] = ref.made_by;
  j["backend"] = ref.backend;
  j["dt_over_rayleigh"] = ref.dt_over_rayleigh;
  j["skin_d"] = ref.skin;
  j["rebuild_trigger"] = ref.rebuild_trigger;
  j["seeds"] = ref.seeds;
  j["wall_s"] = ref.wall_seconds;
  j["cpu_s"] = ref.cpu_seconds;
  j["particle_steps_per_s"] = ref.particle_steps_per_second;
  j["steps"] = ref.steps;
  j["flow_rate"] = {{"valid", ref.flow_rate.valid}, {"kg_per_s", ref.flow_rate.rate},
                    {"uncertainty_kg_per_s", ref.flow_rate.uncertainty},
                    {"scatter_kg_per_s", number_or_null(ref.flow_rate_scatter)}, {"note", ref.flow_rate.note}};
  j["arch_height"] = {{"m", number_or_null(ref.arch_height)}, {"scatter_m", number_or_null(ref.arch_height_scatter)}};
  return j.dump(2) + "\n";
}

HopperAccuracyRun read_hopper_reference(const std::string& path, const HopperReferenceKey& expected) {
  std::string text;
  if (!read_whole_file(path, text)) throw std::runtime_error("--reference-from " + path + ": cannot be read");
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("what") || j["what"] != "sandglass accuracy: hopper reference")
    throw std::runtime_error("--reference-from " + path + ": not a reference.json written by sandglass accuracy");
  try {
    const nlohmann::json& k = j.at("key");
    const nlohmann::json want = {{"scene", expected.scene}, {"scene_hash", expected.scene_hash},
                                 {"grains", expected.grains}, {"end_time_s", expected.end_time},
                                 {"settle_time_s", expected.settle_time}, {"seed", expected.seed}};
    static const char* why[] = {"scene", "scene_hash", "grains", "end_time_s", "settle_time_s", "seed"};
    static const char* flag[] = {"--scene", "--scene (the file was edited)", "--grains", "--hopper-time",
                                 "--settle-time", "the scene's seed"};
    for (int i = 0; i < 6; ++i)
      if (k.at(why[i]) != want.at(why[i]))
        throw std::runtime_error("--reference-from " + path + ": key." + why[i] + " is " + show(k.at(why[i])) +
                                 ", this sweep has " + show(want.at(why[i])) + "; the reference is of another " +
                                 "configuration (" + flag[i] + "): run it again or give the same settings");
    HopperAccuracyRun r;
    // Written before builds were stamped (2026-12-14): unknown.
    r.made_by = j.contains("sandglass_version") ? j["sandglass_version"].get<std::string>() : "unknown";
    r.backend = j.at("backend").get<std::string>();
    r.dt_over_rayleigh = j.at("dt_over_rayleigh").get<double>();
    r.skin = j.at("skin_d").get<double>();
    r.rebuild_trigger = j.at("rebuild_trigger").get<double>();
    r.seeds = j.at("seeds").get<int>();
    r.wall_seconds = j.at("wall_s").get<double>();
    r.cpu_seconds = j.at("cpu_s").get<double>();
    r.particle_steps_per_second = j.at("particle_steps_per_s").get<double>();
    r.steps = j.at("steps").get<std::uint64_t>();
    const nlohmann::json& f = j.at("flow_rate");
    r.flow_rate.valid = f.at("valid").get<bool>();
    r.flow_rate.rate = f.at("kg_per_s").get<double>();
    r.flow_rate.uncertainty = f.at("uncertainty_kg_per_s").get<double>();
    r.flow_rate.note = f.at("note").get<std::string>();
    r.flow_rate_scatter = number_or_nan(f.at("scatter_kg_per_s"));
    r.arch_height = number_or_nan(j.at("arch_height").at("m"));
    r.arch_height_scatter = number_or_nan(j.at("arch_height").at("scatter_m"));
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("--reference-from " + path + ": " + e.what());
  }
}

}  // namespace sg
