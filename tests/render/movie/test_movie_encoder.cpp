// The movie a user gets: encoded on the background thread, checked from outside with ffprobe and
// ffmpeg (codec, pixel format, size, frame count, duration, faststart, colours), and the queue's
// behaviour when frames come faster than the encoder takes them.
#include "render/movie/movie_encoder.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/io/atomic_file.h"
#include "movie_probe.h"
#include "support/cli.h"
#include "support/temp_dir_test.h"
#include "test_frames.h"

namespace sg::render {
namespace {

namespace fs = std::filesystem;
using test::kSquareSide;

class MovieEncoderTest : public test::TempDirTest {
 protected:
  MovieSettings settings(const std::string& name, int width = 320, int height = 240) const {
    MovieSettings s;
    s.path = path(name);
    s.width = width;
    s.height = height;
    return s;
  }
  // Every file in the test's folder: a finished movie and nothing else (no temporary file).
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

// Encodes the 45-frame moving-squares movie at 30 fps, 320×240; rows padded to 1,296 bytes.
void encode_squares(const MovieSettings& s, int frames) {
  const std::size_t stride = 4 * static_cast<std::size_t>(s.width) + 16;
  MovieEncoder encoder(s);
  for (int k = 0; k < frames; ++k)
    encoder.push(test::moving_squares_frame(s.width, s.height, k, stride).data(), stride, k / 30.0);
  encoder.finish();
  EXPECT_EQ(encoder.stats().frames_pushed, frames);
  EXPECT_EQ(encoder.stats().frames_encoded, frames);
}

// Mean absolute difference per channel between an RGB24 frame and an RGBA frame (packed rows).
double mean_abs_difference(const std::vector<std::uint8_t>& rgb, const std::vector<std::uint8_t>& rgba) {
  double sum = 0;
  const std::size_t pixels = rgb.size() / 3;
  for (std::size_t i = 0; i < pixels; ++i)
    for (int c = 0; c < 3; ++c) sum += std::abs(int(rgb[3 * i + c]) - int(rgba[4 * i + c]));
  return sum / (3.0 * static_cast<double>(pixels));
}

TEST_F(MovieEncoderTest, WritesAnH264Mp4ThatFfprobeReadsWithTheRightFramesAndDuration) {
  const MovieSettings s = settings("squares.mp4");
  encode_squares(s, 45);

  EXPECT_EQ(files(), std::vector<std::string>{"squares.mp4"});  // renamed, no temporary file left
  const test::ProbedMovie m = test::probe_movie(s.path);
  EXPECT_EQ(m.codec_name, "h264");
  EXPECT_EQ(m.pix_fmt, "yuv420p");
  EXPECT_EQ(m.width, 320);
  EXPECT_EQ(m.height, 240);
  EXPECT_EQ(m.frames_decoded, 45);
  EXPECT_EQ(m.avg_frame_rate, "30/1");
  EXPECT_EQ(m.color_space, "bt709");  // the tags that tell players how to turn it back into RGB
  EXPECT_EQ(m.color_range, "tv");
  // 45 frames of 1/30 s each: exactly 1.5 s, the last frame included (a last frame of no duration
  // would give 1.467 s, within one frame of 1.5 but not right).
  EXPECT_NEAR(m.duration_s, 1.5, 1e-3);

  // faststart: the index (moov) comes before the frames (mdat).
  const std::vector<std::string> boxes = test::top_level_boxes(s.path);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin());
}

// yuv420p + x264 is lossy: flat colours come back within a few levels (tolerance 4 of 255 inside
// the squares, away from the edges where chroma is shared with the background; measured: 1.6 at
// most), and the whole frame within 1.5 levels on average (measured: 0.24). A wrong matrix (BT.601
// instead of the BT.709 the stream is tagged with) is off by 6 to 25 levels. The decoded frame 20 must match pushed frame 20 better than frames 19
// and 21 (the squares move 1–3 px a frame): frames are neither lost, doubled nor reordered.
TEST_F(MovieEncoderTest, ADecodedFrameHasThePushedColoursAndPositions) {
  const MovieSettings s = settings("squares.mp4");
  encode_squares(s, 45);
  constexpr int k = 20;
  const std::vector<std::uint8_t> rgb = test::decode_frame_rgb(s.path, k, s.width, s.height);
  ASSERT_FALSE(rgb.empty());

  for (const auto& sq : test::moving_squares()) {
    const int x0 = sq.x0 + sq.dx * k + 4, y0 = sq.y0 + sq.dy * k + 4;
    double mean[3] = {0, 0, 0};
    int n = 0;
    for (int y = y0; y < y0 + kSquareSide - 8; ++y)
      for (int x = x0; x < x0 + kSquareSide - 8; ++x, ++n)
        for (int c = 0; c < 3; ++c) mean[c] += rgb[3 * (y * s.width + x) + c];
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mean[c] / n, sq.rgb[c], 4.0) << "square starting at " << sq.x0 << "," << sq.y0 << " channel " << c;
  }
  const std::size_t packed = 4 * static_cast<std::size_t>(s.width);
  const double here = mean_abs_difference(rgb, test::moving_squares_frame(s.width, s.height, k, packed));
  EXPECT_LT(here, 1.5);
  EXPECT_LT(here, mean_abs_difference(rgb, test::moving_squares_frame(s.width, s.height, k - 1, packed)));
  EXPECT_LT(here, mean_abs_difference(rgb, test::moving_squares_frame(s.width, s.height, k + 1, packed)));
}

// A queue of 2 frames and noise frames that x264 at 'slow' takes many milliseconds each to encode,
// pushed as fast as the copy allows: push() must wait (blocked_pushes > 0) and every frame must
// reach the file.
TEST_F(MovieEncoderTest, PushingFasterThanTheEncoderBlocksAndDropsNothing) {
  MovieSettings s = settings("noise.mp4", 640, 480);
  s.queue_frames = 2;
  s.preset = "slow";
  constexpr int frames = 40;
  std::vector<std::vector<std::uint8_t>> noise;
  for (unsigned i = 0; i < 4; ++i) noise.push_back(test::noise_frame(s.width, s.height, i));
  MovieEncoder encoder(s);
  for (int k = 0; k < frames; ++k) encoder.push(noise[k % 4].data(), 4 * 640, k / 30.0);
  encoder.finish();

  const MovieEncoder::Stats st = encoder.stats();
  EXPECT_GT(st.blocked_pushes, 0);
  EXPECT_GT(st.blocked_s, 0.0);
  EXPECT_EQ(st.frames_encoded, frames);
  EXPECT_EQ(test::probe_movie(s.path).frames_decoded, frames);
}

TEST_F(MovieEncoderTest, MalformedPushesAreRefusedWithTheReason) {
  const MovieSettings s = settings("bad_push.mp4");
  MovieEncoder encoder(s);
  const auto frame = test::moving_squares_frame(320, 240, 0, 4 * 320);
  try {
    encoder.push(frame.data(), 4 * 320 - 4, 0.0);
    FAIL() << "a short stride was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stride of 1276 bytes is less than 1280"), std::string::npos) << e.what();
  }
  EXPECT_THROW(encoder.push(nullptr, 4 * 320, 0.0), std::invalid_argument);
  encoder.push(frame.data(), 4 * 320, 1.0);
  try {
    encoder.push(frame.data(), 4 * 320, 0.5);
    FAIL() << "a decreasing time was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must not decrease"), std::string::npos) << e.what();
  }
  encoder.finish();
  EXPECT_THROW(encoder.push(frame.data(), 4 * 320, 2.0), std::logic_error);
  EXPECT_THROW(encoder.finish(), std::logic_error);
  EXPECT_EQ(test::probe_movie(s.path).frames_decoded, 1);  // only the good frame
}

// A run that throws before finish(): the half-encoded movie is removed, an older movie at the target
// stays as it was.
TEST_F(MovieEncoderTest, DestructionWithoutFinishLeavesTheTargetUntouched) {
  const MovieSettings s = settings("kept.mp4");
  write_file_atomically(s.path, "an older movie");
  {
    MovieEncoder encoder(s);
    for (int k = 0; k < 10; ++k)
      encoder.push(test::moving_squares_frame(320, 240, k, 4 * 320).data(), 4 * 320, k / 30.0);
  }
  EXPECT_EQ(test::read_text(s.path), "an older movie");
  EXPECT_EQ(files(), std::vector<std::string>{"kept.mp4"});
}

// A write error on the encoding thread: the file-size limit of the process (RLIMIT_FSIZE, 64 KiB here)
// makes writes beyond it fail with EFBIG, as a full disk would with ENOSPC. The error must come out
// of a later push() or of finish(), naming the movie, and leave no file behind.
TEST_F(MovieEncoderTest, AnEncodingThreadErrorIsReportedByALaterPushOrFinish) {
  MovieSettings s = settings("too_big.mp4", 640, 480);
  s.queue_frames = 2;
  write_file_atomically(s.path, "an older movie");
  std::vector<std::vector<std::uint8_t>> noise;
  for (unsigned i = 0; i < 4; ++i) noise.push_back(test::noise_frame(s.width, s.height, i));

  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // else the kernel kills the process at the limit
  rlimit small = old_limit;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);

  std::string error;
  int pushed = 0;
  try {
    MovieEncoder encoder(s);
    for (; pushed < 200; ++pushed) encoder.push(noise[pushed % 4].data(), 4 * 640, pushed / 30.0);
    encoder.finish();
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  ASSERT_FALSE(error.empty()) << "200 noise frames of 640x480 fitted in 64 KiB";
  EXPECT_NE(error.find("movie '" + s.path + "'"), std::string::npos) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_EQ(test::read_text(s.path), "an older movie");
  EXPECT_EQ(files(), std::vector<std::string>{"too_big.mp4"});
}

}  // namespace
}  // namespace sg::render
