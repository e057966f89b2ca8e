// The picture flags of `sandglass run` (--frames, --every, --movie, --fps, --size and the view flags)
// judged against the scene before the run takes its output folder's lock or writes a file, so that a
// value the renderer or the encoder would refuse (an odd --size for the movie's yuv420p) is a flag
// error with nothing left behind, not a failure once the run has started.
#pragma once

#include <string>

#include "apps/sandglass/commands.h"
#include "core/scene/scene.h"

namespace sg::app {

// Throws std::runtime_error naming the flag, what is wrong and what is allowed. `out` is the run's
// output folder (made by the run: a movie may go into it before it exists).
void refuse_bad_frame_flags(const RunArgs& args, const Scene& scene, const std::string& out);

}  // namespace sg::app
