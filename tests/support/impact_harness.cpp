#include "support/impact_harness.h"

#include "core/scene/scene_loader.h"
#include "support/paths.h"

namespace sg::test {

std::string source_path(const std::string& relative) { return source_dir() + "/" + relative; }

Scene load_repo_scene(const std::string& relative) { return load_scene_file(source_path(relative)).scene; }

}  // namespace sg::test
