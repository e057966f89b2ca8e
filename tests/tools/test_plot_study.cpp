// tools/plot_statistics.py on a study folder (a short real study: 2 outlets × 2 seeds of the test hopper):
// every study_*.png and the outlets' field plots decode (stb_image) to the size the script states, no
// temporary file is left, and a broken study.json or a missing arch_band.csv is named.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.h"
#include "support/paths.h"
#include "support/plot_check.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string plot_script() { return test::source_dir() + "/tools/plot_statistics.py"; }

// A short real study: outlets 3 d and 4 d of the study test hopper, 2 seeds, 0.85 s (the slow part, run
// once: ctest runs each test in a process of its own). Empty on failure, with the output printed.
std::string run_study(const std::string& dir) {
  fs::create_directories(dir);
  std::ofstream(dir + "/hopper.toml") << test::study_hopper();
  const test::CliResult r = test::run_sandglass("study " + dir + "/hopper.toml --outlet 3d,4d --seeds 2 --time 0.85 " +
                                                "--backend cpu --threads 2 --out " + dir + "/study");
  if (r.code == 0) return dir + "/study";
  std::fprintf(stderr, "study failed:\n%s\n", r.output.c_str());
  return "";
}

TEST(PlotStudy, StudyPlotsDecodeToTheirStatedSizeAndBrokenStudiesAreNamed) {
  if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
  const std::string study = run_study(test::fresh_temp_dir("plot_study"));
  ASSERT_FALSE(study.empty()) << "the study that provides the inputs failed";
  const test::CliResult r = test::run_shell(plot_script() + " " + study);
  ASSERT_EQ(r.code, 0) << r.output;
  const struct {
    std::string file;
    int w, h;
  } expected[] = {{"study_beverloo.png", 1200, 900},   {"study_arch_heights.png", 1000, 650},
                  {"study_arches.png", 1000, 700},     {"study_profiles.png", 1800, 1400},
                  {"study_centerline.png", 900, 700},  {"study_flux.png", 1200, 550},
                  {"outlet_4d/fields.png", 1800, 640}, {"outlet_4d/centerline.png", 1200, 600}};
  for (const auto& e : expected) {
    const std::string path = study + "/" + e.file;
    EXPECT_EQ(test::png_size(path), std::make_pair(e.w, e.h)) << path;
    EXPECT_NE(r.output.find("wrote " + path + " (" + std::to_string(e.w) + "x" + std::to_string(e.h) + " px)"),
              std::string::npos)
        << r.output;
  }
  EXPECT_NE(r.output.find("outlet_4d: W = "), std::string::npos) << r.output;
  for (const auto& entry : fs::recursive_directory_iterator(study))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << entry.path();

  // A missing arch band, then a study.json without outlets, each named.
  const std::string copy = test::fresh_temp_dir("plot_study_broken");
  fs::copy(study, copy, fs::copy_options::recursive);
  fs::remove(copy + "/outlet_3d/arch_band.csv");
  test::CliResult b = test::run_shell(plot_script() + " " + copy);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find(copy + "/outlet_3d/arch_band.csv: missing"), std::string::npos) << b.output;
  { std::ofstream(copy + "/study.json") << "{\"outlets\": []}"; }
  b = test::run_shell(plot_script() + " " + copy);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find(copy + "/study.json: no outlets or no fits in it"), std::string::npos) << b.output;
}

}  // namespace
}  // namespace sg
