// The settings' checks: every problem listed at once, each naming the setting and what is allowed.
#include "render/movie/movie_settings.h"

#include <gtest/gtest.h>

namespace sg::render {
namespace {

std::string all(const std::vector<std::string>& problems) {
  std::string out;
  for (const auto& p : problems) out += p + "\n";
  return out;
}

TEST(MovieSettings, TheDefaultsWithASizeAndAPathAreValid) {
  MovieSettings s;
  s.path = "movie.mp4";
  s.width = 1920;
  s.height = 1080;
  EXPECT_TRUE(s.validate().empty()) << all(s.validate());
}

TEST(MovieSettings, EveryBadValueIsListed) {
  MovieSettings s;
  s.path = "movie.MP4";  // the extension's case does not matter
  s.width = 1920;
  s.height = 1080;
  s.fps = 0;
  s.crf = 52;
  s.preset = "quick";
  s.threads = -1;
  s.queue_frames = 0;
  const std::vector<std::string> problems = s.validate();
  ASSERT_EQ(problems.size(), 5u) << all(problems);
  EXPECT_EQ(problems[0], "fps: 0 frames per second: must be a whole number from 1 to 240");
  EXPECT_EQ(problems[1], "crf = 52: must be from 0 (lossless) to 51 (smallest)");
  EXPECT_EQ(problems[2], "preset = 'quick': must be one of ultrafast, superfast, veryfast, faster, fast, medium, "
                         "slow, slower, veryslow, placebo");
  EXPECT_EQ(problems[3], "threads = -1: must be from 0 (automatic) to 256");
  EXPECT_EQ(problems[4], "queue_frames = 0: must be from 1 to 256");
}

TEST(MovieSettings, FlagChecksSayWhatIsAllowed) {
  EXPECT_EQ(movie_path_problem("out.mp4"), "");
  EXPECT_EQ(movie_path_problem("out.mkv"), "'out.mkv' must end in .mp4 (the movie is an MP4 file)");
  EXPECT_EQ(movie_path_problem("mp4"), "'mp4' must end in .mp4 (the movie is an MP4 file)");
  EXPECT_EQ(fps_problem(30), "");
  EXPECT_EQ(fps_problem(-5), "-5 frames per second: must be a whole number from 1 to 240");
  EXPECT_EQ(fps_problem(241), "241 frames per second: must be a whole number from 1 to 240");
}

}  // namespace
}  // namespace sg::render
