// For the tests of the PNG plots of tools/: where the scripts are, whether they can run here, the size of
// a PNG, and a Python package that hides a real one.
#pragma once

#include <string>
#include <utility>

namespace sg::test {

// Why the plots cannot be made and checked on this machine (no libstb-dev to decode them, or no
// matplotlib and numpy for /usr/bin/python3); empty if they can.
std::string cannot_plot();

// Width and height of the PNG at `path`, or {0, 0} if it does not decode (or without libstb-dev).
std::pair<int, int> png_size(const std::string& path);

// The checkout's tools/plot_statistics.py (run it as a program: its #! names /usr/bin/python3).
std::string plot_statistics_script();

// Writes DIR/<module>/__init__.py that raises ImportError, so that with PYTHONPATH=DIR the module reads
// as not installed; returns DIR.
std::string hide_python_module(const std::string& dir, const std::string& module);

}  // namespace sg::test
