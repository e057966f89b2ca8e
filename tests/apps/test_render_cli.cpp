// `sandglass run --frames`, `sandglass render` and the renderer's flags, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/io/vtu_writer.h"
#include "render/image.h"
#include "render/scene_builder.h"
#include "support/cli.h"
#include "support/image_compare.h"
#include "support/paths.h"

namespace sg {
namespace {

// The CLI picks the platform itself; without one the commands fail, and these tests say why.
bool gl_works(std::string* why) {
  const test::CliResult r = test::run_sandglass("bench-render --grains 10 --frames 1 --size 64x64");
  if (r.code != 0) *why = r.output;
  return r.code == 0;
}

TEST(RenderCli, RunWritesFramesAtTheCadenceAndRenderDrawsASnapshot) {
  std::string why;
  if (!gl_works(&why)) GTEST_SKIP() << "no OpenGL platform: " << why;
  const std::string dir = test::fresh_temp_dir("render_cli_frames");
  const test::CliResult r =
      test::run_sandglass("run " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --time 0.02 --out " +
                          dir + "/out --frames " + dir + "/frames --every 0.01 --size 160x120 --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("frames       3 written"), std::string::npos) << r.output;  // t = 0, 0.01, 0.02 s
  const render::RgbaImage last = render::read_png(dir + "/frames/frame_000002.png");
  EXPECT_EQ(last.width, 160);
  EXPECT_EQ(last.height, 120);
  EXPECT_FALSE(std::filesystem::exists(dir + "/frames/frame_000003.png"));

  const std::string snapshot = dir + "/out/snapshots/snapshot_000000.vtu";
  ASSERT_TRUE(std::filesystem::exists(snapshot)) << r.output;
  const test::CliResult s = test::run_sandglass("render " + snapshot + " -o " + dir +
                                                "/snap.png --size 200x100 --scene " + test::source_dir() +
                                                "/tests/data/scenes/small_hopper.toml");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_EQ(render::read_png(dir + "/snap.png").width, 200);

  // --size auto:H: as wide as the tall hopper needs, an even number of pixels.
  ASSERT_EQ(test::run_sandglass("render " + snapshot + " -o " + dir + "/fit.png --size auto:240 --scene " +
                                test::source_dir() + "/tests/data/scenes/small_hopper.toml")
                .code,
            0);
  const render::RgbaImage fit = render::read_png(dir + "/fit.png");
  EXPECT_EQ(fit.height, 240);
  EXPECT_LT(fit.width, 240);
  EXPECT_EQ(fit.width % 2, 0);

  // --no-hud and --no-colour-bar: no text (near-white pixels) in the HUD's corner or the bar's strip.
  const auto white_pixels = [](const render::RgbaImage& im, int x0, int x1, int y1) {
    int n = 0;
    for (int y = 0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint8_t* p = &im.pixels[(std::size_t(y) * im.width + x) * 4];
        n += p[0] > 200 && p[1] > 200 && p[2] > 200;
      }
    return n;
  };
  const std::string plain = "render " + snapshot + " --size 320x240 --scene " + test::source_dir() +
                            "/tests/data/scenes/small_hopper.toml -o " + dir;
  ASSERT_EQ(test::run_sandglass(plain + "/with.png").code, 0);
  const test::CliResult bare = test::run_sandglass(plain + "/bare.png --no-hud --no-colour-bar");
  ASSERT_EQ(bare.code, 0) << bare.output;
  const render::RgbaImage with = render::read_png(dir + "/with.png"), without = render::read_png(dir + "/bare.png");
  EXPECT_GT(white_pixels(with, 0, 100, 60), 5) << "the HUD's text";
  EXPECT_EQ(white_pixels(without, 0, 100, 60), 0);
  EXPECT_GT(white_pixels(with, 230, 320, 240), 10) << "the colour bar's labels";
  EXPECT_EQ(white_pixels(without, 230, 320, 240), 0);

  // --heat-map over the snapshot: the run's fields.csv (this short run wrote none: named in the error),
  // or the one --fields gives, here 4 × 3 cells of contacts per grain above the outlet.
  const test::CliResult missing = test::run_sandglass(plain + "/heat.png --heat-map");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.output.find("--heat-map: no " + dir + "/out/fields.csv"), std::string::npos) << missing.output;
  std::string csv = "x_m,z_m,samples,mean_vx_m_s,mean_vz_m_s,mean_speed_m_s,packing_fraction,contacts_per_grain,"
                    "free_fall_fraction_eps_0.1,no_contact_fraction\n";
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i)
      csv += std::to_string(-0.015 + 0.01 * i) + "," + std::to_string(0.005 + 0.01 * k) + ",50,0,0,0,0.5," +
             std::to_string(1.5 * i) + ",0,0\n";
  std::ofstream(dir + "/fields.csv") << csv;
  const test::CliResult heat = test::run_sandglass(plain + "/heat.png --heat-map --heat-field contacts --fields " +
                                                   dir + "/fields.csv");
  ASSERT_EQ(heat.code, 0) << heat.output;
  const render::RgbaImage h = render::read_png(dir + "/heat.png");
  int coloured = 0;  // turbo's saturated colours, which the plain frame has nowhere
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x) {
      const std::uint8_t* p = h.at(x, y);
      coloured += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 120;
    }
  EXPECT_GT(coloured, 200) << "the heat map and its bar";
}

TEST(RenderCli, TheColourRangeIsTheSameInEveryFrameOfARun) {
  std::string why;
  if (!gl_works(&why)) GTEST_SKIP() << "no OpenGL platform: " << why;
  const std::string dir = test::fresh_temp_dir("render_cli_range");
  // From rest (t = 0) into the discharge (the outlet opens at 0.15 s): the fastest grain changes by far.
  const test::CliResult r = test::run_sandglass("run " + test::source_dir() + "/tests/data/scenes/small_hopper.toml " +
                                                "--time 0.3 --no-snapshots --out " + dir + "/out --frames " + dir +
                                                "/frames --every 0.3 --size 320x240 --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  const render::RgbaImage first = render::read_png(dir + "/frames/frame_000000.png");
  const render::RgbaImage last = render::read_png(dir + "/frames/frame_000001.png");
  render::ViewOptions o;
  o.width = 320, o.height = 240;
  const render::PixelRect bar = render::colour_bar_rect(o);
  // The bar and its tick labels (below the "faster" cap, which may come and go) are the same pixels.
  int differ = 0;
  for (int y = int(bar.y); y < 240; ++y)
    for (int x = int(bar.x) - 1; x < 320; ++x) differ += std::memcmp(first.at(x, y), last.at(x, y), 3) != 0;
  EXPECT_EQ(differ, 0) << "the colour bar changed between t = 0 and t = 0.3 s";
}

// A snapshot carries its scene, its outlet and the run's colours: drawn alone, it is the run's frame.
TEST(RenderCli, ASnapshotIsDrawnAsTheRunsFrameOfThatTime) {
  std::string why;
  if (!gl_works(&why)) GTEST_SKIP() << "no OpenGL platform: " << why;
  const std::string dir = test::fresh_temp_dir("render_cli_as_run");
  const std::string scene = test::source_dir() + "/tests/data/scenes/small_hopper.toml";
  const test::CliResult r = test::run_sandglass("run " + scene + " --time 0.02 --out " + dir + "/out --frames " + dir +
                                                "/frames --every 0.02 --size 200x150 --no-hud --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const auto& [snapshot, frame] :
       {std::pair{"snapshot_000000", "frame_000000"}, {"snapshot_000001", "frame_000001"}}) {
    const std::string png = dir + "/" + snapshot + ".png";
    const test::CliResult s = test::run_sandglass("render " + dir + "/out/snapshots/" + snapshot + ".vtu -o " + png +
                                                  " --size 200x150 --no-hud");
    ASSERT_EQ(s.code, 0) << s.output;
    EXPECT_EQ(s.output.find("warning"), std::string::npos) << s.output;
    const test::ImageDifference d = test::compare_images(render::read_png(dir + "/frames/" + frame + ".png"),
                                                         render::read_png(png), test::ImageTolerance{});
    EXPECT_TRUE(d.within(test::ImageTolerance{})) << snapshot << " against the run's " << frame << ": " << d.describe();
  }
}

// A scene that is not the snapshot's is refused, not drawn around its grains; a snapshot of an older
// sandglass (no scene, no free-fall flags) is drawn with what there is, and says what it lacks.
TEST(RenderCli, AnotherScenesWallsAreRefusedAndAnOlderSnapshotSaysWhatItLacks) {
  std::string why;
  if (!gl_works(&why)) GTEST_SKIP() << "no OpenGL platform: " << why;
  const std::string dir = test::fresh_temp_dir("render_cli_scene_check");
  const std::string hopper = test::source_dir() + "/tests/data/scenes/small_hopper.toml";
  const std::string silo = test::source_dir() + "/tests/data/scenes/small_silo.toml";
  ASSERT_EQ(test::run_sandglass("run " + hopper + " --time 0.001 --out " + dir + "/out --threads 1").code, 0);
  const std::string snap = dir + "/out/snapshots/snapshot_000000.vtu";
  const std::string render = "render " + snap + " --size 160x120 -o " + dir;
  const test::CliResult wrong = test::run_sandglass(render + "/silo.png --scene " + silo);
  EXPECT_EQ(wrong.code, 1) << wrong.output;
  EXPECT_NE(wrong.output.find("--scene " + silo + " (a silo \"small_silo\""), std::string::npos) << wrong.output;
  EXPECT_NE(wrong.output.find("is not the scene of " + snap + " (a quasi-2D hopper \"small_hopper\""),
            std::string::npos)
      << wrong.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/silo.png"));
  EXPECT_EQ(test::run_sandglass(render + "/same.png --scene " + hopper).code, 0);  // its own scene is fine

  // The same grains as an older sandglass wrote them: the grains alone.
  SnapshotExtras extras;
  const ParticleState grains = read_vtu(snap, nullptr, &extras);
  EXPECT_EQ(extras.free_fall.size(), grains.size());
  const std::string old = dir + "/old.vtu";
  write_vtu(old, make_host_view(grains), 0.0);
  const test::CliResult plain = test::run_sandglass("render " + old + " --size 160x120 -o " + dir + "/old.png");
  EXPECT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(plain.output.find("warning: " + old + " carries no scene (written by an older sandglass): no walls"),
            std::string::npos)
      << plain.output;
  EXPECT_NE(plain.output.find("no grain is marked as free-falling"), std::string::npos) << plain.output;
  const test::CliResult old_silo = test::run_sandglass("render " + old + " --size 160x120 -o " + dir +
                                                       "/old_silo.png --scene " + silo);
  EXPECT_EQ(old_silo.code, 1) << old_silo.output;
  EXPECT_NE(old_silo.output.find("does not fit " + old), std::string::npos) << old_silo.output;
  const test::CliResult old_hopper = test::run_sandglass("render " + old + " --size 160x120 -o " + dir +
                                                         "/old_hopper.png --scene " + hopper);
  EXPECT_EQ(old_hopper.code, 0) << old_hopper.output;
  EXPECT_NE(old_hopper.output.find("drawn in the walls of " + hopper), std::string::npos) << old_hopper.output;
}

// Grains that cannot be drawn are refused by name before any OpenGL is set up (so this runs anywhere).
TEST(RenderCli, ASnapshotWithGrainsThatCannotBeDrawnIsRefused) {
  const std::string dir = test::fresh_temp_dir("render_bad_grains");
  std::filesystem::create_directories(dir);
  struct Case {
    double z, radius;
    std::string says;
  };
  const Case cases[] = {{std::nan(""), 0.002, "grain 1 (id 1) has position nan m; positions must be finite"},
                        {1e300, 0.002, "grain 1 (id 1) has position 1e+300 m"},
                        {0.01, -0.002, "grain 1 (id 1) has radius -0.002 m; radii must be > 0"},
                        {0.01, 1e9, "grain 1 (id 1) has radius 1e+09 m"}};
  for (const Case& c : cases) {
    ParticleState s;
    s.resize(2);
    s.id = {0, 1};
    s.radius = {0.002, c.radius};
    s.mass = {1e-4, 1e-4};
    s.z = {0.01, c.z};
    const std::string snap = dir + "/bad.vtu";
    write_vtu(snap, make_host_view(s), 0.0);
    const test::CliResult r = test::run_sandglass("render " + snap + " -o " + dir + "/bad.png");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(snap + ": " + c.says), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
  }
  const test::CliResult jpg = test::run_sandglass("render " + dir + "/bad.vtu -o " + dir + "/out.jpg");
  EXPECT_EQ(jpg.code, 105) << jpg.output;
  EXPECT_NE(jpg.output.find("render writes PNG only; name the file *.png"), std::string::npos) << jpg.output;
}

TEST(RenderCli, BadFlagsNameTheFlagAndWhatIsAllowed) {
  const test::CliResult size = test::run_sandglass("bench-render --grains 10 --size 1920");
  EXPECT_NE(size.code, 0);
  EXPECT_NE(size.output.find("--size: \"1920\": expected WIDTHxHEIGHT"), std::string::npos) << size.output;
  const test::CliResult range = test::run_sandglass("bench-render --grains 10 --size 64x64 --speed-range 2");
  EXPECT_NE(range.code, 0);
  EXPECT_NE(range.output.find("--speed-range: \"2\": expected LO:HI"), std::string::npos) << range.output;
  const test::CliResult region = test::run_sandglass("bench-render --grains 10 --size 64x64 --region 0:1");
  EXPECT_NE(region.code, 0);
  EXPECT_NE(region.output.find("--region: \"0:1\": expected X0:X1,Z0:Z1"), std::string::npos) << region.output;
  const test::CliResult size_auto = test::run_sandglass("bench-render --grains 10 --size auto:9");
  EXPECT_NE(size_auto.code, 0);
  EXPECT_NE(size_auto.output.find("--size: \"auto:9\": expected auto, auto:HEIGHT"), std::string::npos)
      << size_auto.output;
  const test::CliResult gl = test::run_sandglass("bench-render --gl vulkan");
  EXPECT_NE(gl.code, 0);
  EXPECT_NE(gl.output.find("--gl"), std::string::npos) << gl.output;
  const test::CliResult every = test::run_sandglass("run --frames /tmp/x");
  EXPECT_NE(every.code, 0);
  EXPECT_NE(every.output.find("--every"), std::string::npos) << every.output;
}

TEST(RenderCli, AnUnknownSandglassGlIsRefused) {
  const std::string cmd = "SANDGLASS_GL=metal " + test::cli_path() + " bench-render --grains 10 --size 64x64 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int code = pclose(p);
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("SANDGLASS_GL = \"metal\": unknown OpenGL platform"), std::string::npos) << out;
}

}  // namespace
}  // namespace sg
