// The helpers of scene_samples.h.
#include "support/scene_samples.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene_loader.h"

namespace sg::test {

namespace {

// Occurrences of `needle` in `text`.
std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

}  // namespace

// [SECTION] Editing a scene text ---------------------------------------------------------------------

std::string edited(const std::string& base, const std::string& from, const std::string& to) {
  if (count_of(base, from) != 1) throw std::logic_error("test scene edit: \"" + from + "\" must occur exactly once");
  std::string out = base;
  out.replace(out.find(from), from.size(), to);
  return out;
}

int line_of(const std::string& text, const std::string& marker) {
  if (count_of(text, marker) != 1)
    throw std::logic_error("test scene line: \"" + marker + "\" must occur exactly once");
  const std::size_t at = text.find(marker);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// [SECTION] Loading ----------------------------------------------------------------------------------

Scene load(const std::string& text, const std::string& name) {
  try {
    return load_scene_string(text, name).scene;
  } catch (const SceneError& e) {
    throw std::runtime_error(std::string("scene refused:\n") + e.what());
  }
}

std::vector<std::string> loads(const std::string& text) { return load_scene_string(text, kFile).warnings; }

std::vector<std::string> load_errors(const std::string& text) {
  try {
    load_scene_string(text, kFile);
  } catch (const SceneError& e) {
    return e.errors();
  }
  return {};
}

std::string study_hopper(int grains, const std::string& outlet) {
  std::string t = edited(kNamedHopper, "height = 0.1", "height = 0.2");
  t = edited(t, "outlet_width = 0.012", "outlet_width = " + outlet + "\nsettle_time = 0.25");
  t = edited(t, "dt_fraction = 0.1", "dt_fraction = 0.2");
  t = edited(t, "count = 60", "count = " + std::to_string(grains));
  return t + "\n[flow]\nsteady_after = 0.1\n";
}

std::string early_study_hopper() {
  const std::string t = edited(study_hopper(), "settle_time = 0.25", "settle_time = 0.1");
  return edited(t, "steady_after = 0.1", "steady_after = 0.05");
}

std::string listed(const std::vector<std::string>& messages) {
  std::string s;
  for (const auto& m : messages) s += "\n  " + m;
  return s.empty() ? "\n  (none)" : s;
}

::testing::AssertionResult rejected(const std::string& text, int line, const std::string& key,
                                    const std::vector<std::string>& says) {
  const std::vector<std::string> errors = load_errors(text);
  if (errors.empty()) return ::testing::AssertionFailure() << "the scene loaded; expected an error at " << key;
  const std::string head = std::string(kFile) + ":" + std::to_string(line) + ": " + key + ": ";
  for (const auto& e : errors) {
    if (e.rfind(head, 0) != 0) continue;
    bool all = true;
    for (const auto& f : says) all = all && e.find(f) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::string want;
  for (const auto& f : says) want += " [" + f + "]";
  return ::testing::AssertionFailure() << "no error starting \"" << head << "\" containing" << want
                                       << "; errors were:" << listed(errors);
}

}  // namespace sg::test
