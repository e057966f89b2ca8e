// Running the `sandglass` binary as a user runs it, for the tests of the command line: its exit code and
// what it printed, files read back whole, and fresh output directories.
#pragma once

#include <string>

namespace sg::test {

struct CliResult {
  int code;            // the exit status; -1 if the binary did not exit normally
  std::string output;  // stdout and stderr
};

// Runs a shell command line, stderr joined to stdout.
CliResult run_command(const std::string& command);

// Runs test::cli_path() with these arguments (as a shell would split them), stderr joined to stdout.
CliResult run_sandglass(const std::string& args);

// The whole file, byte for byte; empty if it cannot be read.
std::string read_text(const std::string& path);

// ::testing::TempDir() + "sandglass_" + name, removed if it exists (not created).
std::string fresh_temp_dir(const std::string& name);

}  // namespace sg::test
