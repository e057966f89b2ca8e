// `sandglass study --resume DIR`: the flags a study's checkpoint records (study_checkpoints.h), and
// the study they make again.
#pragma once

#include <string>

#include "apps/sandglass/study_checkpoints.h"
#include "apps/sandglass/study_command.h"

namespace sg::app {

// The flags of `a` as the checkpoint records them; `backend_name` is the backend that runs
// (Backend::name(): "cpu", "cuda-float", "cuda-double").
std::string study_flags_text(const StudyArgs& a, const std::string& backend_name);

// The study of `r` as it was started, with the --threads and --checkpoint-every of `given`; any other
// flag in `given` is refused (std::runtime_error naming it).
StudyArgs resumed_study(const StudyArgs& given, const CommandResume& r);

}  // namespace sg::app
