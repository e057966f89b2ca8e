// What make_backend would refuse in a backend kind and its options alone, for a command to refuse
// before it writes anything (`sandglass run` checks it before taking its output folder's lock).
#pragma once

#include <string>

#include "core/backend/backend.h"

namespace sg {

// --precision float on the CPU, --backend cuda without a usable GPU: throws std::runtime_error naming
// the flag. make_backend makes the same check.
void check_backend_choice(const std::string& kind, const BackendOptions& opt);

}  // namespace sg
