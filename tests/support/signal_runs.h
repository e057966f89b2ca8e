// A `sandglass` command interrupted as a user or a scheduler interrupts it: started in the background,
// signalled once its first checkpoint is on disk, its exit code and output read back.
#pragma once

#include <string>

#include "support/cli.h"

namespace sg::test {

// Starts `sandglass args` in the background, waits for `out`/checkpoint.sgc, waits `delay` s more, then
// sends `signals` (e.g. "-9", or "-INT -TERM": one after the other). The output is "exit=N" (the
// command's exit status) followed by what the command printed (kept in `out`.log).
CliResult run_and_signal(const std::string& args, const std::string& out, double delay, const std::string& signals);

}  // namespace sg::test
