// `sandglass bench`: the standard benchmark scenes on one backend, printed as a table (and JSON).
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace sg::app {

struct BenchArgs {
  std::string backend = "auto";
  std::string precision;         // CUDA: float (default) | double
  std::string json;              // also write JSON here
  int threads = 0;               // CPU threads, 0 = all
  std::optional<double> scale;   // step multiplier; default 1 (GPU) or 0.01 (CPU)
  std::string only;              // substring filter on case names
  bool specialisations = false;  // run specialisation_bench_cases() instead of the standard cases
  std::vector<int> replicas;     // --replicas 1,16,64,256: replica_bench_cases() instead
};

void add_bench_options(CLI::App& cmd, BenchArgs& args);
int bench_command(const BenchArgs& a);

}  // namespace sg::app
