// `sandglass validate`: the Chung & Ooi (2011) impact benchmarks, run from the embedded validation
// scenes through a real backend and compared with their analytical expectations. docs/validation.md
// says what each benchmark checks and lists the formulas.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace sg::app {

struct ValidateArgs {
  std::string backend = "auto";  // cpu | cuda | auto (CUDA when a GPU is present)
  std::string out;               // output folder; empty = sandglass-output/validation
  std::string precision;         // CUDA: float (default) | double
  int threads = 1;               // CPU threads (the impact scenes hold one or two grains)
};

// Exit code of a validation in which at least one checked case is out of its tolerance.
constexpr int kValidationFailed = 3;

void add_validate_options(CLI::App& cmd, ValidateArgs& args);

// Runs every case of tests 1, 2, 3, 5, 6 and 7, prints one table row per case and a summary, and writes
// <out>/validation.csv (every row) and <out>/chung_ooi_test5_curve.csv (ψ, ψ′, Ω′ per material over
// ψ = 0.25 … 20). Returns 0 when every checked case passes, kValidationFailed otherwise. Throws
// std::runtime_error when the backend cannot be made or the embedded reference data is inconsistent.
int validate_command(const ValidateArgs& args);

}  // namespace sg::app
