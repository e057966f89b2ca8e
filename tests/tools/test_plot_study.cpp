// tools/plot_statistics.py on a study folder (a short real study: 2 outlets × 2 seeds of the test hopper):
// every study_*.png and the outlets' field plots decode (stb_image) to the size the script states, no
// temporary file is left, and a broken study.json or a missing arch_band.csv is named. Then the recorded
// study of docs/study (a copy): the legends give each fit's χ²/dof and χ² test, a line h = a + b D0 the
// data reject is not drawn (and one they do not reject is, with its errors and R²), and the 2D and slot
// forms are one curve where they coincide, two where they do not.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/cli.h"
#include "support/paths.h"
#include "support/plot_check.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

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
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " " + study);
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
  test::CliResult b = test::run_shell(test::plot_statistics_script() + " " + copy);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find(copy + "/outlet_3d/arch_band.csv: missing"), std::string::npos) << b.output;
  { std::ofstream(copy + "/study.json") << "{\"outlets\": []}"; }
  b = test::run_shell(test::plot_statistics_script() + " " + copy);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find(copy + "/study.json: no outlets or no fits in it"), std::string::npos) << b.output;
}

// A copy of the recorded study (docs/study), with `edits` (text, replacement) made to its study.json.
std::string recorded_study(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string copy = test::fresh_temp_dir(name);
  fs::copy(test::source_dir() + "/docs/study", copy, fs::copy_options::recursive);
  std::string json = test::read_text(copy + "/study.json");
  for (const auto& [text, replacement] : edits) {
    const std::size_t at = json.find(text);
    EXPECT_NE(at, std::string::npos) << text;
    if (at != std::string::npos) json.replace(at, text.size(), replacement);
  }
  std::ofstream(copy + "/study.json", std::ios::binary) << json;
  return copy;
}

// The line of `output` that starts with `prefix` (after the indent), or "" if none.
std::string printed_line(const std::string& output, const std::string& prefix) {
  const std::size_t at = output.find("  " + prefix);
  return at == std::string::npos ? "" : output.substr(at + 2, output.find('\n', at) - at - 2);
}

TEST(PlotStudy, RecordedStudyLegendsGiveEachFitsChiSquareTest) {
  if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
  const std::string study = recorded_study("plot_recorded_study", {});
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + study);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::png_size(study + "/study_beverloo.png"), std::make_pair(1200, 900));
  // C = 0.851 ± 0.005 beside its χ²/dof = 25.5 and the verdict; the free exponent beside it, not rejected.
  EXPECT_EQ(printed_line(r.output, "legend: Beverloo"),
            "legend: Beverloo, exponent 3/2 (2D and slot forms: one curve): / C = 0.851 ± 0.005 (2D), 1.881 ± 0.054 "
            "(slot), k = 1.64 ± 0.03 / χ²/dof = 127.4/5 = 25.5, p = 8.6e-26: rejected by its χ² (p < 0.01)");
  EXPECT_EQ(printed_line(r.output, "legend: free exponent ("),
            "legend: free exponent (2D and slot forms: one curve): / b = 1.561 ± 0.009, k = 1.35 / χ²/dof = "
            "8.882/4 = 2.22, p = 0.064: not rejected (p ≥ 0.01)");
  EXPECT_NE(r.output.find("legend: exponent 3/2: χ²/dof = 25.5, rejected"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: free exponent: χ²/dof = 2.22, not rejected"), std::string::npos) << r.output;
  // The three lines h = a + b D0 miss their points by many σ: none is drawn, each says why.
  for (const std::string name : {"free-fall fraction arch", "contact-number arch", "velocity (acceleration) arch"})
    EXPECT_NE(printed_line(r.output, "legend: " + name + ": line $h = a + b\\,D_0$ not drawn, / χ²/dof = "), "")
        << name << "\n"
        << r.output;
  EXPECT_NE(printed_line(r.output, "legend: velocity (acceleration) arch: line")
                .find("χ²/dof = 58.93/5 = 11.8, p = 2e-11: rejected by its χ² (p < 0.01) / (a = -1.49 ± 0.18 mm, "
                      "b = 0.497 ± 0.007, $R^2$ = 0.999)"),
            std::string::npos)
      << r.output;
  // Titles name the scene and what is plotted, never the folder.
  EXPECT_EQ(r.output.find("title: " + study), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: hopper_study: flow rate against outlet width, mean ± se over 8 seeds"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("title: hopper_study: arch heights, mean ± se over 8 seeds"), std::string::npos) << r.output;
}

TEST(PlotStudy, LinesAndCurvesFollowTheirFits) {
  if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
  // The velocity line's χ² made small (3 on 5 dof): drawn, with its errors and R²; the slot form's k
  // moved: its curve no longer coincides with the 2D one, so each is drawn with its own label.
  const std::string study = recorded_study("plot_edited_study", {{"\"chi2\": 58.92593077815587", "\"chi2\": 3.0"},
                                                                 {"\"k\": 1.6424534589006357", "\"k\": 1.5"}});
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + study);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(printed_line(r.output, "legend: velocity (acceleration) arch: $h"),
            "legend: velocity (acceleration) arch: $h = a + b\\,D_0$, a = -1.49 ± 0.18 mm, b = 0.497 ± 0.007, $R^2$ "
            "= 0.999 / χ²/dof = 3/5 = 0.6, p = 0.7: not rejected (p ≥ 0.01)");
  EXPECT_NE(printed_line(r.output, "legend: free-fall fraction arch: line $h = a + b\\,D_0$ not drawn"), "");
  EXPECT_EQ(r.output.find("forms: one curve): / C ="), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: Beverloo, exponent 3/2: / C = 0.851 ± 0.005, k = 1.64 ± 0.03 / χ²/dof = 127.4/5"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("legend: Beverloo, exponent 3/2: / C = 1.881 ± 0.054, k = 1.50 ± 0.03"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace sg
