#include "support/switch_runs.h"

#include <memory>

#include "core/sim/simulation.h"
#include "support/state_compare.h"

namespace sg::test {

::testing::AssertionResult switches_leave_the_trajectory_alone(Scene s, const std::string& backend,
                                                                const std::string& precision) {
  // Sampling intervals that share no multiples with the 1 ms discharge check and the 2 ms time series:
  // every switch moves where advance() calls end.
  s.statistics.sample_every = 0.0013;
  s.stability.check_every = 0.0007;
  BackendOptions opt;
  opt.threads = 2;
  opt.precision = precision;
  std::unique_ptr<Simulation> runs[4];
  const char* names[4] = {"all on", "statistics off", "stability off", "both off"};
  for (int k = 0; k < 4; ++k) {
    Scene sk = s;
    sk.statistics.enabled = !(k & 1);
    sk.stability.enabled = !(k & 2);
    runs[k] = std::make_unique<Simulation>(sk, backend, opt);
    runs[k]->run(sk.end_time, nullptr);
  }
  if (!runs[0]->fields()) return ::testing::AssertionFailure() << "the run with statistics on sampled no fields";
  for (int k = 1; k < 4; ++k) {
    if (runs[k]->steps() != runs[0]->steps())
      return ::testing::AssertionFailure() << names[k] << ": " << runs[k]->steps() << " steps, all on " << runs[0]->steps();
    const ::testing::AssertionResult same = same_values(runs[0]->backend().host_view(), runs[k]->backend().host_view());
    if (!same) return ::testing::AssertionFailure() << names[k] << " against all on: " << same.message();
  }
  return ::testing::AssertionSuccess();
}

}  // namespace sg::test
