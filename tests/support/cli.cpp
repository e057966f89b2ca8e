#include "support/cli.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "support/paths.h"

namespace sg::test {

CliResult run_sandglass(const std::string& args) { return run_command(cli_path() + " " + args); }

CliResult run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CliResult r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string fresh_temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "sandglass_" + name;
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

}  // namespace sg::test
