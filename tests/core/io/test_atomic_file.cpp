#include "core/io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public test::TempDirTest {
 protected:
  // Names of the entries in the test directory, sorted: shows any temp file left behind.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
};

// The message of the std::runtime_error that f throws; a test failure if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::runtime_error";
  return "";
}

TEST_F(AtomicFileTest, CommitRenamesTempOntoPathAndLeavesNoTempFile) {
  const std::string p = path("out.txt");
  {
    AtomicFile f(p);
    EXPECT_EQ(f.temp_path(), p + ".tmp." + std::to_string(::getpid()));
    f.stream() << "hello\n";
    // Before commit only the temp file exists: readers never see a partial `out.txt`.
    EXPECT_TRUE(fs::exists(f.temp_path()));
    EXPECT_FALSE(fs::exists(p));
    f.commit();
  }
  EXPECT_EQ(read(p), "hello\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, CommitReplacesExistingFile) {
  const std::string p = path("out.txt");
  write_file_atomically(p, "old content that is longer");
  AtomicFile f(p);
  f.stream() << "new";
  EXPECT_EQ(read(p), "old content that is longer");  // untouched until commit
  f.commit();
  EXPECT_EQ(read(p), "new");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, DestroyedWithoutCommitLeavesOldFileAndNoTempFile) {
  const std::string p = path("out.txt");
  write_file_atomically(p, "old");
  {
    AtomicFile f(p);
    f.stream() << "new content that must never appear";
    f.stream().flush();
  }
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, DestroyedWithoutCommitCreatesNoFile) {
  {
    AtomicFile f(path("never.txt"));
    f.stream() << "x";
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFileTest, MissingDirectoryErrorNamesPathAndReason) {
  const std::string p = path("missing/out.txt");
  const std::string msg = error_of([&] { AtomicFile f(p); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOENT)), std::string::npos) << msg;
}

TEST_F(AtomicFileTest, FileInPlaceOfDirectoryErrorNamesPathAndReason) {
  write_file_atomically(path("blocker"), "");
  const std::string p = path("blocker/out.txt");
  const std::string msg = error_of([&] { write_file_atomically(p, "x"); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(ENOTDIR)), std::string::npos) << msg;
}

TEST_F(AtomicFileTest, ReadOnlyDirectoryErrorNamesPathAndReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write into read-only directories";
  fs::create_directory(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string p = path("ro/out.txt");
  const std::string msg = error_of([&] { write_file_atomically(p, "x"); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::strerror(EACCES)), std::string::npos) << msg;
}

TEST_F(AtomicFileTest, FailedRenameRemovesTempAndNamesPath) {
  // A directory at the target path: rename(file, directory) fails even for root.
  const std::string p = path("target");
  fs::create_directory(p);
  AtomicFile f(p);
  f.stream() << "x";
  const std::string msg = error_of([&] { f.commit(); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_directory(p));
  EXPECT_EQ(entries(), std::vector<std::string>{"target"});
}

TEST_F(AtomicFileTest, SecondCommitThrows) {
  AtomicFile f(path("out.txt"));
  f.commit();
  EXPECT_THROW(f.commit(), std::runtime_error);
  EXPECT_EQ(read(path("out.txt")), "");
}

TEST_F(AtomicFileTest, WriteFileAtomicallyKeepsBytesExactly) {
  const std::string contents("a\0b\r\nc\n\xff", 8);
  write_file_atomically(path("bin"), contents);
  EXPECT_EQ(read(path("bin")), contents);
  EXPECT_EQ(entries(), std::vector<std::string>{"bin"});
}

TEST_F(AtomicFileTest, ReadWholeFileGivesTheBytesWritten) {
  const std::string contents("a\0b\r\nc\n\xff", 8);
  write_file_atomically(path("bin"), contents);
  std::string text = "untouched";
  ASSERT_TRUE(read_whole_file(path("bin"), text));
  EXPECT_EQ(text, contents);
  text = "untouched";
  EXPECT_FALSE(read_whole_file(path("missing"), text));
  EXPECT_EQ(text, "untouched");
}

TEST_F(AtomicFileTest, EnsureDirectoryCreatesParentsAndIsIdempotent) {
  const std::string d = path("a/b/c");
  ensure_directory(d);
  EXPECT_TRUE(fs::is_directory(d));
  ensure_directory(d);
  ensure_directory(d + "/");
  EXPECT_TRUE(fs::is_directory(d));
  write_file_atomically(d + "/f", "ok");  // usable
  EXPECT_EQ(read(d + "/f"), "ok");
}

TEST_F(AtomicFileTest, EnsureDirectoryNamesFileInTheWay) {
  write_file_atomically(path("plain"), "");
  // The file is the target itself, or a parent of it.
  for (const std::string& d : {path("plain"), path("plain/sub/dir")}) {
    const std::string msg = error_of([&] { ensure_directory(d); });
    EXPECT_NE(msg.find(d), std::string::npos) << msg;
    EXPECT_NE(msg.find("'" + path("plain") + "' exists and is not a directory"),
              std::string::npos)
        << msg;
  }
  EXPECT_TRUE(fs::is_regular_file(path("plain")));
}

}  // namespace
}  // namespace sg
