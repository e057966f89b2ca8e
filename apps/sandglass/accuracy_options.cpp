// The options of `sandglass accuracy` (accuracy_command.h): what each flag takes and its range.
#include "apps/sandglass/accuracy_command.h"
#include "apps/sandglass/cli_checks.h"

namespace sg::app {

void add_accuracy_options(CLI::App& cmd, AccuracyArgs& a) {
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto")->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--precision", a.precisions,
                 "Comma list of float, double (default: double on the CPU, float,double on CUDA)");
  cmd.add_option("--dt", a.dt_fractions, "Comma list of dt / T_R (default 0.02,0.05,0.1,0.2,0.3,0.5)");
  cmd.add_option("--skin", a.skins, "Hopper neighbour skins, largest diameters (default 0.15,0.3,0.6)");
  cmd.add_option("--rebuild", a.rebuild_triggers,
                 "Comma list of hopper rebuild triggers: the fraction of the skin a grain may move before "
                 "the list is rebuilt (default 0.5, which misses no contact; up to 1)");
  cmd.add_option("--reference-dt", a.reference_dt, "dt / T_R of the hopper reference run (default 0.02, double)")
      ->check(CLI::Range(1e-4, 1.0));
  cmd.add_option("--reference-skin", a.reference_skin, "Skin of the reference run (default 0.3)")
      ->check(CLI::Range(1e-3, 2.0));
  cmd.add_option("--reference-seeds", a.reference_seeds,
                 "Reference runs with seeds seed, seed+1, ... (default 1): their mean is the reference, "
                 "their spread the scatter of one run")
      ->check(CLI::Range(1, 100));
  cmd.add_option("--reference-from", a.reference_from,
                 "reference.json of an earlier sweep of the same scene, grains, times and seed: compare "
                 "against it instead of running the reference again")
      ->check(CLI::ExistingFile)
      ->excludes("--reference-dt")
      ->excludes("--reference-skin")
      ->excludes("--reference-seeds");
  cmd.add_option("--cases", a.cases, "Comma list of impact, hopper (default both)");
  cmd.add_option("--scene", a.scene, "Hopper or silo scene (default: the embedded default hopper)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--grains", a.grains, "Grains poured into the hopper (default: the scene's)")
      ->check(CLI::Range(10, 200000000));
  cmd.add_option("--hopper-time", a.hopper_time, "Simulated time of each hopper run, s (default: the scene's)")
      ->check(kPositive);
  cmd.add_option("--settle-time", a.settle_time, "s with the outlet closed (default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--out", a.out, "Output folder (default sandglass-output/accuracy)");
  cmd.add_flag("!--no-plot", a.plot, "Do not run the plot script (it is still written)");
}

}  // namespace sg::app
