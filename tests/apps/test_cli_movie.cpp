// `sandglass run --movie`, as a user runs it: the movie is a real H.264 MP4 with one frame per 1/fps
// simulated second, the same frames the PNG frames show, checked from outside with ffprobe/ffmpeg.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/image.h"
#include "render/movie/movie_probe.h"
#include "support/cli.h"
#include "support/paths.h"

namespace sg {
namespace {

TEST(CliMovie, RunWritesAMovieBesideItsPngFrames) {
  const test::CliResult gl = test::run_sandglass("bench-render --grains 10 --frames 1 --size 64x64");
  if (gl.code != 0) GTEST_SKIP() << "no OpenGL platform: " << gl.output;
  const std::string dir = test::fresh_temp_dir("cli_movie");
  const test::CliResult r = test::run_sandglass(
      "run " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --time 0.1 --no-snapshots --threads 1 --out " +
      dir + " --movie " + dir + "/discharge.mp4 --fps 30 --frames " + dir + "/frames --every " + std::to_string(1.0 / 30) +
      " --size 320x240");
  ASSERT_EQ(r.code, 0) << r.output;
  // t = 0, 1/30, …, 3/30 s: 4 frames in both.
  const test::ProbedMovie m = test::probe_movie(dir + "/discharge.mp4");
  EXPECT_EQ(m.codec_name, "h264");
  EXPECT_EQ(m.width, 320);
  EXPECT_EQ(m.height, 240);
  EXPECT_EQ(m.frames_decoded, 4);
  EXPECT_NEAR(m.duration_s, 4.0 / 30, 0.5 / 30);
  EXPECT_TRUE(std::filesystem::exists(dir + "/frames/frame_000003.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/frames/frame_000004.png"));
  // The last movie frame is the last PNG frame, within the loss of yuv420p + x264.
  const render::RgbaImage png = render::read_png(dir + "/frames/frame_000003.png");
  const std::vector<std::uint8_t> rgb = test::decode_frame_rgb(dir + "/discharge.mp4", 3, 320, 240);
  ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
  double diff = 0;
  for (std::size_t p = 0; p < 320u * 240u; ++p)
    for (int c = 0; c < 3; ++c) diff += std::abs(int(rgb[3 * p + c]) - int(png.pixels[4 * p + c]));
  EXPECT_LT(diff / (320.0 * 240.0 * 3.0), 6.0) << "mean channel difference between the movie and the PNG frame";
}

TEST(CliMovie, BadMovieFlagsAreRefusedWithTheFlagNamed) {
  const test::CliResult avi = test::run_sandglass("run --movie out.avi");
  EXPECT_NE(avi.code, 0);
  EXPECT_NE(avi.output.find("--movie"), std::string::npos) << avi.output;
  EXPECT_NE(avi.output.find(".mp4"), std::string::npos) << avi.output;
  const test::CliResult fps = test::run_sandglass("run --movie out.mp4 --fps 0");
  EXPECT_NE(fps.code, 0);
  EXPECT_NE(fps.output.find("--fps"), std::string::npos) << fps.output;
}

}  // namespace
}  // namespace sg
