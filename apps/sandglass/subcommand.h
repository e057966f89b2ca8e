// One row of the table of `sandglass` sub-commands (main.cpp): its name and one-line description, as
// `sandglass --help` lists them, the function that adds its options to CLI11 and the one that runs it.
// A sub-command lives in its own file with an Args struct and two functions:
//   void add_NAME_options(CLI::App& cmd, NameArgs& args);  // the options, their checks and help texts
//   int NAME_command(const NameArgs& args);                // the exit code; throws on failure
// and takes one row: subcommand<NameArgs>("name", "What it does", add_NAME_options, NAME_command).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>

namespace sg::app {

struct Subcommand {
  const char* name;
  const char* description;
  std::function<void(CLI::App&)> add_options;  // called once, on the sub-command's own CLI::App
  std::function<int()> run;                    // after parsing, with the values the options filled in
};

// A row whose two functions share one Args, filled by the parser and read by the command.
template <class Args>
Subcommand subcommand(const char* name, const char* description, void (*add_options)(CLI::App&, Args&),
                      int (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  return {name, description, [args, add_options](CLI::App& cmd) { add_options(cmd, *args); },
          [args, run] { return run(*args); }};
}

// A row of a sub-command without options.
inline Subcommand subcommand(const char* name, const char* description, int (*run)()) {
  return {name, description, [](CLI::App&) {}, run};
}

}  // namespace sg::app
