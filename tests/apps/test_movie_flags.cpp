// The movie flags' checks as CLI11 reports them: the flag's name, the value and what is allowed.
#include "apps/sandglass/movie_flags.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace sg::app {
namespace {

struct ParsedFlags {
  std::string error;  // CLI11's message, empty when the flags were accepted
  std::string movie;
  int fps = 30;
};

ParsedFlags parse(std::vector<std::string> args) {
  ParsedFlags r;
  CLI::App app{"movie flags"};
  app.add_option("--movie", r.movie)->check(movie_path_check());
  app.add_option("--fps", r.fps)->check(fps_check());
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    r.error = e.what();
  }
  return r;
}

TEST(MovieFlags, GoodValuesPass) {
  const ParsedFlags r = parse({"--movie", "out/discharge.mp4", "--fps", "60"});
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.movie, "out/discharge.mp4");
  EXPECT_EQ(r.fps, 60);
}

TEST(MovieFlags, BadValuesAreRefusedNamingTheFlag) {
  EXPECT_EQ(parse({"--movie", "out.avi"}).error, "--movie: 'out.avi' must end in .mp4 (the movie is an MP4 file)");
  EXPECT_EQ(parse({"--fps", "0"}).error, "--fps: 0 frames per second: must be a whole number from 1 to 240");
  EXPECT_EQ(parse({"--fps", "29.97"}).error, "--fps: '29.97' is not a whole number of frames per second");
  EXPECT_EQ(parse({"--fps", "fast"}).error, "--fps: 'fast' is not a whole number of frames per second");
}

}  // namespace
}  // namespace sg::app
