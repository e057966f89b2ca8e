// Refusals before any frame is encoded: odd sizes, a wrong or unwritable path, a missing encoder. Each
// names the movie and says what is allowed, and no file is left behind.
#include "render/movie/mp4_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "movie_probe.h"
#include "support/temp_dir_test.h"

namespace sg::render {
namespace {

namespace fs = std::filesystem;

class Mp4WriterTest : public test::TempDirTest {
 protected:
  MovieSettings settings(const std::string& file, int width = 320, int height = 240) const {
    MovieSettings s;
    s.path = file;
    s.width = width;
    s.height = height;
    return s;
  }
  // The message of the exception that opening a writer with `s` throws; empty if none was thrown.
  static std::string opening_error(const MovieSettings& s) {
    try {
      Mp4Writer writer(s);
    } catch (const std::exception& e) {
      return e.what();
    }
    return {};
  }
  bool folder_is_empty() const { return fs::is_empty(dir_); }
};

#define EXPECT_MESSAGE_HAS(message, text) \
  EXPECT_NE((message).find(text), std::string::npos) << "message: " << (message)

TEST_F(Mp4WriterTest, OddSizesAreRefusedWithTheEvenNeighbours) {
  const std::string w = opening_error(settings(path("odd.mp4"), 321, 240));
  EXPECT_MESSAGE_HAS(w, "movie '" + path("odd.mp4") + "'");
  EXPECT_MESSAGE_HAS(w, "width = 321 pixels is odd");
  EXPECT_MESSAGE_HAS(w, "render at 320 or 322");
  const std::string h = opening_error(settings(path("odd.mp4"), 320, 239));
  EXPECT_MESSAGE_HAS(h, "height = 239 pixels is odd");
  EXPECT_MESSAGE_HAS(opening_error(settings(path("tiny.mp4"), 8, 240)), "width = 8 pixels: must be from 16 to 8192");
  EXPECT_TRUE(folder_is_empty());
}

TEST_F(Mp4WriterTest, PathsThatAreNotAWritableMp4AreRefused) {
  EXPECT_MESSAGE_HAS(opening_error(settings(path("movie.avi"))), "must end in .mp4");
  EXPECT_MESSAGE_HAS(opening_error(settings("")), "the movie path is empty");
  fs::create_directory(path("folder.mp4"));
  EXPECT_MESSAGE_HAS(opening_error(settings(path("folder.mp4"))), "is a directory");
  EXPECT_MESSAGE_HAS(opening_error(settings(path("missing/movie.mp4"))),
                     "the folder '" + path("missing") + "' of movie '" + path("missing/movie.mp4") + "' does not exist");
  fs::remove(path("folder.mp4"));
  EXPECT_TRUE(folder_is_empty());
}

// /proc refuses new files even to root, so this runs everywhere.
TEST_F(Mp4WriterTest, AnUnwritableFolderIsReportedWithTheTemporaryFileAndTheReason) {
  const std::string e = opening_error(settings("/proc/movie.mp4"));
  EXPECT_MESSAGE_HAS(e, "movie '/proc/movie.mp4': cannot create the temporary file '/proc/movie.mp4.tmp.");
  EXPECT_FALSE(fs::exists("/proc/movie.mp4"));
}

TEST_F(Mp4WriterTest, AReadOnlyFolderIsReportedAsPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into read-only directories";
  fs::create_directory(path("ro"));
  fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_MESSAGE_HAS(opening_error(settings(path("ro/movie.mp4"))), "Permission denied");
  EXPECT_TRUE(fs::is_empty(path("ro")));
}

TEST_F(Mp4WriterTest, AMissingEncoderIsNamed) {
  try {
    find_video_encoder("no_such_h264_encoder");
    FAIL() << "an encoder that does not exist was found";
  } catch (const std::runtime_error& e) {
    EXPECT_MESSAGE_HAS(std::string(e.what()), "the video encoder 'no_such_h264_encoder' is not available");
  }
  EXPECT_NO_THROW(find_video_encoder("libx264"));  // what movies use: CI's FFmpeg has it
}

// The writer on its own (no thread): finish() renames, and until then an older movie stays.
TEST_F(Mp4WriterTest, TheTargetIsReplacedOnlyByFinish) {
  const MovieSettings s = settings(path("replace.mp4"), 64, 48);
  std::vector<std::uint8_t> grey(64 * 48 * 4, 128);
  Mp4Writer first(s);
  first.write_frame(grey.data(), 64 * 4);
  first.finish();
  const auto first_size = fs::file_size(s.path);

  Mp4Writer second(s);
  for (int k = 0; k < 30; ++k) second.write_frame(grey.data(), 64 * 4);
  EXPECT_EQ(fs::file_size(s.path), first_size);  // still the first movie
  EXPECT_TRUE(fs::exists(second.temp_path()));
  second.finish();
  EXPECT_FALSE(fs::exists(second.temp_path()));
  EXPECT_EQ(test::probe_movie(s.path).frames_decoded, 30);
}

}  // namespace
}  // namespace sg::render
