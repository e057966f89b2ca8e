#include "apps/sandglass/study_resume.h"

#include <stdexcept>

#include "core/io/text.h"

namespace sg::app {

std::string study_flags_text(const StudyArgs& a, const std::string& backend_name) {
  CommandFlags f;
  f["outlets"] = a.outlets;
  f["seeds"] = std::to_string(a.seeds);
  f["first_seed"] = a.first_seed;
  if (a.time) f["time"] = printf_string("%.17g", *a.time);
  f["profile_heights"] = a.profile_heights;
  std::string precision = a.precision;
  backend_flags(backend_name, f["backend"], precision);
  f["precision"] = precision;
  f["threads"] = std::to_string(a.threads);
  if (!a.checkpoint_every.empty()) f["checkpoint_every"] = a.checkpoint_every;
  return command_flags_text("study", f);
}

StudyArgs resumed_study(const StudyArgs& given, const CommandResume& r) {
  refuse_changes_on_resume("study", given.given, given.scene);
  StudyArgs a;
  const std::string& path = r.checkpoint.path;
  try {
    a.outlets = r.flag("outlets");
    a.seeds = std::stoi(r.flag("seeds"));
    a.first_seed = r.flag("first_seed");
    if (r.flags.count("time")) a.time = std::stod(r.flag("time"));
    a.profile_heights = r.flag("profile_heights");
    a.backend = r.flag("backend");
    a.precision = r.flag("precision");
    a.threads = given.threads > 0 ? given.threads : std::stoi(r.flag("threads"));
  } catch (const std::logic_error&) {  // std::stoi and std::stod: not a number
    throw std::runtime_error(path + ": the checkpoint's study flags are not this build's; start the study again");
  }
  a.checkpoint_every = !given.checkpoint_every.empty()     ? given.checkpoint_every
                       : r.flags.count("checkpoint_every") ? r.flag("checkpoint_every")
                                                           : "";
  a.out = a.resume = given.resume;
  return a;
}

}  // namespace sg::app
