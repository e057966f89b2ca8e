#include "support/plot_check.h"

#include <filesystem>
#include <fstream>

#ifdef SANDGLASS_HAVE_STB
#include <stb_image.h>
#endif

#include "support/cli.h"
#include "support/paths.h"

namespace sg::test {

std::string cannot_plot() {
#ifndef SANDGLASS_HAVE_STB
  return "built without libstb-dev: cannot decode PNGs (tools/bootstrap.sh installs it)";
#else
  if (run_shell("/usr/bin/python3 -c 'import matplotlib, numpy'").code != 0)
    return "/usr/bin/python3 cannot import matplotlib and numpy (Debian python3-matplotlib, python3-numpy)";
  return "";
#endif
}

std::pair<int, int> png_size(const std::string& path) {
#ifdef SANDGLASS_HAVE_STB
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(path.c_str(), &w, &h, &channels, 0);
  if (!pixels) return {0, 0};
  stbi_image_free(pixels);
  return {w, h};
#else
  (void)path;
  return {0, 0};
#endif
}

std::string plot_statistics_script() { return source_dir() + "/tools/plot_statistics.py"; }

std::string hide_python_module(const std::string& dir, const std::string& module) {
  std::filesystem::create_directories(dir + "/" + module);
  std::ofstream(dir + "/" + module + "/__init__.py")
      << "raise ModuleNotFoundError(\"No module named '" << module << "'\", name='" << module << "')\n";
  return dir;
}

}  // namespace sg::test
