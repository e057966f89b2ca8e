#include "core/sim/hopper_reference.h"

#include "core/io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/io/json_text.h"
#include <stdexcept>
#include <vector>

namespace sg {

namespace {

// JSON has no NaN: a missing scatter or arch is null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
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
  j["key"] = {{"scene", key.scene},         {"scene_hash", key.scene_hash},     {"grains", key.grains},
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
  j["flow_rate"] = {{"valid", ref.flow_rate.valid},
                    {"kg_per_s", ref.flow_rate.rate},
                    {"uncertainty_kg_per_s", ref.flow_rate.uncertainty},
                    {"scatter_kg_per_s", number_or_null(ref.flow_rate_scatter)},
                    {"note", ref.flow_rate.note}};
  j["arch_height"] = {{"m", number_or_null(ref.arch_height)}, {"scatter_m", number_or_null(ref.arch_height_scatter)}};
  return json_file_text(j);
}

namespace {

// Every field of a reference.json checked as it is read: a corrupt or hand-edited file must not pass as
// a reference (a negative uncertainty would mark every row "within noise").
class ReferenceReader {
 public:
  ReferenceReader(const nlohmann::json& j, const std::string& path) : j_(j), path_(path) {}
  const nlohmann::json& at(const std::string& dotted) const {
    const nlohmann::json* v = &j_;
    std::size_t from = 0;
    while (true) {
      const std::size_t dot = dotted.find('.', from);
      const std::string key = dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
      if (!v->is_object() || !v->contains(key)) fail(dotted, "missing");
      v = &(*v)[key];
      if (dot == std::string::npos) return *v;
      from = dot + 1;
    }
  }
  // A number (not a string of one) for which `ok` holds; `allowed` says what that is.
  double number(const std::string& key, bool (*ok)(double), const char* allowed) const {
    const nlohmann::json& v = at(key);
    if (!v.is_number()) fail(key, "is " + show(v) + "; a number " + allowed + " is required");
    const double x = v.get<double>();
    if (!ok(x)) fail(key, "is " + show(v) + "; it must be " + allowed);
    return x;
  }
  // A number as number() checks it, or null (none was measured): NaN.
  double number_or_null(const std::string& key, bool (*ok)(double), const char* allowed) const {
    return at(key).is_null() ? std::numeric_limits<double>::quiet_NaN() : number(key, ok, allowed);
  }
  std::string text(const std::string& key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_string()) fail(key, "is " + show(v) + "; a string is required");
    return v.get<std::string>();
  }
  bool boolean(const std::string& key) const {
    const nlohmann::json& v = at(key);
    if (!v.is_boolean()) fail(key, "is " + show(v) + "; true or false is required");
    return v.get<bool>();
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw std::runtime_error("--reference-from " + path_ + ": " + key + " " + why);
  }

 private:
  const nlohmann::json& j_;
  const std::string& path_;
};

bool positive(double x) { return x > 0 && std::isfinite(x); }
bool non_negative(double x) { return x >= 0 && std::isfinite(x); }
bool whole_positive(double x) { return x >= 1 && x == std::floor(x) && x < 1e9; }
bool whole_non_negative(double x) { return x >= 0 && x == std::floor(x) && x < 1.8e19; }
bool fraction(double x) { return x > 0 && x <= 1; }

// The JSON text parsed, or the first key that occurs twice in one object (the parser keeps the last).
nlohmann::json parse_without_duplicates(const std::string& text, const std::string& path) {
  std::vector<std::vector<std::string>> keys;
  std::string twice;
  const nlohmann::json j = nlohmann::json::parse(
      text,
      [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        if (event == nlohmann::json::parse_event_t::object_start) keys.emplace_back();
        else if (event == nlohmann::json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
        else if (event == nlohmann::json::parse_event_t::key && !keys.empty()) {
          const std::string k = parsed.get<std::string>();
          if (std::find(keys.back().begin(), keys.back().end(), k) != keys.back().end() && twice.empty()) twice = k;
          keys.back().push_back(k);
        }
        return true;
      },
      false);
  if (!twice.empty())
    throw std::runtime_error("--reference-from " + path + ": the key \"" + twice +
                             "\" occurs twice in one object; which one is meant is unknown");
  return j;
}

}  // namespace

HopperAccuracyRun read_hopper_reference(const std::string& path, const HopperReferenceKey& expected) {
  std::string text;
  if (!read_whole_file(path, text)) throw std::runtime_error("--reference-from " + path + ": cannot be read");
  const nlohmann::json j = parse_without_duplicates(text, path);
  if (j.is_discarded() || !j.is_object() || !j.contains("what") || j["what"] != "sandglass accuracy: hopper reference")
    throw std::runtime_error("--reference-from " + path + ": not a reference.json written by sandglass accuracy");
  const ReferenceReader in(j, path);
  const nlohmann::json want = {
      {"scene", expected.scene},         {"scene_hash", expected.scene_hash},     {"grains", expected.grains},
      {"end_time_s", expected.end_time}, {"settle_time_s", expected.settle_time}, {"seed", expected.seed}};
  static const char* why[] = {"scene", "scene_hash", "grains", "end_time_s", "settle_time_s", "seed"};
  static const char* flag[] = {
      "--scene", "--scene (the file was edited)", "--grains", "--hopper-time", "--settle-time", "the scene's seed"};
  for (int i = 0; i < 6; ++i)
    if (in.at(std::string("key.") + why[i]) != want.at(why[i]))
      throw std::runtime_error("--reference-from " + path + ": key." + why[i] + " is " +
                               show(in.at(std::string("key.") + why[i])) + ", this sweep has " + show(want.at(why[i])) +
                               "; the reference is of another configuration (" + flag[i] +
                               "): run it again or give the same settings");
  HopperAccuracyRun r;
  // Written before builds were stamped (2026-12-14): unknown.
  r.made_by = j.contains("sandglass_version") ? in.text("sandglass_version") : "unknown";
  r.backend = in.text("backend");
  r.dt_over_rayleigh = in.number("dt_over_rayleigh", positive, "> 0");
  r.skin = in.number("skin_d", positive, "> 0");
  r.rebuild_trigger = in.number("rebuild_trigger", fraction, "in (0, 1]");
  r.seeds = static_cast<int>(in.number("seeds", whole_positive, "a whole number ≥ 1"));
  r.wall_seconds = in.number("wall_s", non_negative, "≥ 0");
  r.cpu_seconds = in.number("cpu_s", non_negative, "≥ 0");
  r.particle_steps_per_second = in.number("particle_steps_per_s", non_negative, "≥ 0");
  r.steps = static_cast<std::uint64_t>(in.number("steps", whole_non_negative, "a whole number ≥ 0"));
  r.flow_rate.valid = in.boolean("flow_rate.valid");
  r.flow_rate.rate = in.number("flow_rate.kg_per_s", non_negative, "≥ 0 kg/s");
  r.flow_rate.uncertainty = in.number("flow_rate.uncertainty_kg_per_s", non_negative, "≥ 0 kg/s");
  r.flow_rate.note = in.text("flow_rate.note");
  r.flow_rate_scatter = in.number_or_null("flow_rate.scatter_kg_per_s", non_negative, "≥ 0 kg/s or null");
  r.arch_height = in.number_or_null("arch_height.m", non_negative, "≥ 0 m or null");
  r.arch_height_scatter = in.number_or_null("arch_height.scatter_m", non_negative, "≥ 0 m or null");
  if (r.flow_rate.valid && !(r.flow_rate.rate > 0))
    in.fail("flow_rate.kg_per_s", "is 0 although flow_rate.valid is true; a measured rate is > 0");
  return r;
}

}  // namespace sg
