// `sandglass gui` as a user runs it: a scripted session in a virtual X server (Xvfb, Mesa llvmpipe
// through GLX), and the message without a display.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "render/image.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

const std::string kScene = "/tests/data/scenes/small_hopper.toml";
constexpr int kPanelWidth = 390;  // px: gui/gui_app.h

// Pixels of the view (right of the panels, left of the colour bar) in the free-fall highlight colour,
// magenta (1, 0.1, 0.75) shaded; viridis, turbo, the walls and the background have no such pixel.
int magenta_pixels(const render::RgbaImage& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = kPanelWidth; x < img.width - 200; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += p[0] > 150 && p[1] < 0.35 * p[0] && p[2] > 0.5 * p[0];
    }
  return n;
}

int white_pixels(const render::RgbaImage& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = kPanelWidth; x < img.width - 200; ++x) {
      const std::uint8_t* p = img.at(x, y);
      n += p[0] == 255 && p[1] == 255 && p[2] == 255;
    }
  return n;
}

int distinct_colours(const render::RgbaImage& img) {
  std::vector<char> seen(1 << 18, 0);
  int n = 0;
  for (std::size_t i = 0; i + 3 < img.pixels.size(); i += 4) {
    const int key = (img.pixels[i] >> 2) << 12 | (img.pixels[i + 1] >> 2) << 6 | (img.pixels[i + 2] >> 2);
    n += !seen[key];
    seen[key] = 1;
  }
  return n;
}

// The row of grain `id` in a particles CSV: x, y, z, vx, vy, vz, wx, wy, wz, radius.
std::vector<double> csv_row(const std::string& csv, int id) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    if (std::stoi(cell) != id) continue;
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    return row;
  }
  return {};
}

class GuiCli : public test::TempDirTest {};

TEST_F(GuiCli, ScriptedSessionUnderXvfbPlaysTogglesPicksAndScreenshots) {
  if (test::run_shell("command -v xvfb-run && command -v Xvfb").code != 0) GTEST_SKIP() << "xvfb-run / Xvfb not installed (xvfb, xauth)";
  const std::string a = path("no_highlight.png"), b = path("highlight.png"), c = path("picked.png");
  const std::string script = "speed 50; play 1000; set free-fall off; frames 1; screenshot " + a +
                             "; toggle free-fall; frames 1; screenshot " + b + "; click-grain 0; frames 1; screenshot " + c +
                             "; quit";
  const test::CliResult r = test::run_shell("xvfb-run -a -s '-screen 0 1280x800x24' " + test::cli_path() + " gui " +
                                            test::source_dir() + kScene + " --backend cpu --threads 1 --script '" + script + "'");
  if (r.code == 4 && r.output.find("OpenGL 4.5") != std::string::npos)
    GTEST_SKIP() << "Xvfb gives no OpenGL 4.5 core context: " << r.output;
  if (r.output.find("this build of sandglass has no GUI") != std::string::npos) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.code, 0) << r.output;

  // The screenshots: the whole window, not blank; the highlight shows only when toggled on.
  const render::RgbaImage off = render::read_png(a), on = render::read_png(b), picked = render::read_png(c);
  EXPECT_EQ(on.width, 1280);
  EXPECT_EQ(on.height, 800);
  EXPECT_GT(distinct_colours(on), 100);
  EXPECT_EQ(magenta_pixels(off), 0);
  // 500 grains raining in, 15 ms after their release: most fall freely, at 0.15 m/s, faster than the
  // ½ √(|g| d) = 0.099 m/s from which a picture draws a falling grain as one.
  EXPECT_GT(magenta_pixels(on), 5000);
  EXPECT_GT(white_pixels(picked), white_pixels(on) + 30) << "no ring around the picked grain";

  // The picked grain is the one drawn at grain 0's centre, and its state is the run's at that step.
  std::smatch at, grain;
  ASSERT_TRUE(std::regex_search(r.output, at, std::regex(R"(state at step (\d+) time (\S+) s)"))) << r.output;
  ASSERT_TRUE(std::regex_search(r.output, grain, std::regex(R"(picked grain (\d+) position (\S+) (\S+) (\S+) m velocity (\S+) (\S+) (\S+) m/s)"))) << r.output;
  EXPECT_EQ(at[1].str(), "1000");
  const test::CliResult run = test::run_sandglass("run " + test::source_dir() + kScene + " --backend cpu --threads 1 --no-snapshots --time " +
                                                  at[2].str() + " --out " + path("run"));
  ASSERT_EQ(run.code, 0) << run.output;
  const std::string csv = test::read_text(path("run/particles_final.csv"));
  const std::vector<double> state = csv_row(csv, std::stoi(grain[1].str())), zero = csv_row(csv, 0);
  ASSERT_EQ(state.size(), 10u) << "grain " << grain[1] << " not in the run's particles_final.csv";
  for (int k = 0; k < 6; ++k) {
    const double shown = std::stod(grain[2 + k].str());
    EXPECT_NEAR(shown, state[k], 1e-8 * std::max(1.0, std::abs(state[k]))) << "component " << k;
  }
  // The front view looks along +y: the picked grain covers grain 0's centre in x and z.
  EXPECT_LT(std::hypot(state[0] - zero[0], state[2] - zero[2]), state[9]);
}

// A refused scene edit gets the scene loader's message and the run goes on; a screenshot that cannot be
// written ends the script with exit code 1, naming the file.
TEST_F(GuiCli, RefusedEditsAndUnwritableScreenshotsAreReported) {
  if (test::run_shell("command -v xvfb-run && command -v Xvfb").code != 0) GTEST_SKIP() << "xvfb-run / Xvfb not installed (xvfb, xauth)";
  const std::string missing = path("no/such/folder/shot.png");
  const test::CliResult r = test::run_shell("xvfb-run -a -s '-screen 0 1280x800x24' " + test::cli_path() + " gui " + test::source_dir() +
                                            kScene + " --backend cpu --threads 1 --script 'edit outlet_width -0.01; restart; step; "
                                            "screenshot " + missing + "; quit'");
  if (r.code == 4 && r.output.find("OpenGL 4.5") != std::string::npos)
    GTEST_SKIP() << "Xvfb gives no OpenGL 4.5 core context: " << r.output;
  if (r.output.find("this build of sandglass has no GUI") != std::string::npos) GTEST_SKIP() << r.output;
  EXPECT_EQ(r.code, 1) << r.output;
  const std::regex refused("error: scene panel \\(" + test::source_dir() + kScene + "\\):\\d+: hopper.outlet_width: must be > 0 m");
  EXPECT_TRUE(std::regex_search(r.output, refused)) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
}

TEST(GuiCliNoDisplay, SaysSoPointsToTheHeadlessCommandsAndExitsFour) {
  const test::CliResult r = test::run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + test::cli_path() + " gui " + test::source_dir() + kScene + " 2>&1");
  EXPECT_EQ(r.code, 4) << r.output;
  if (r.output.find("this build of sandglass has no GUI") == std::string::npos)
    EXPECT_NE(r.output.find("no display: neither DISPLAY nor WAYLAND_DISPLAY is set"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sandglass run SCENE --frames DIR --every T"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sandglass run SCENE --movie FILE.mp4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sandglass render SNAPSHOT.vtu"), std::string::npos) << r.output;
}

TEST(GuiCliNoDisplay, ScriptMistakesAreReportedBeforeAnyWindow) {
  const test::CliResult r = test::run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + test::cli_path() + " gui --script 'play 10; jump' 2>&1");
  if (r.output.find("this build of sandglass has no GUI") != std::string::npos) GTEST_SKIP() << r.output;
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--script command 2 \"jump\": unknown command"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sg
