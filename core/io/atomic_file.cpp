#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace sg {

namespace fs = std::filesystem;

namespace {

// The reason for the last failed system call; iostreams do not always leave errno set (e.g. a
// failure detected by the stream itself), hence the fallback.
std::string reason(int err) {
  return err != 0 ? std::strerror(err) : "I/O error";
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " '" + path + "': " + reason(err));
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), temp_path_(temp_path_beside(path)) {
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty path");
  errno = 0;
  out_.open(temp_path_, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!out_.is_open())
    fail("cannot create temporary file '" + temp_path_ + "' for", path_, errno);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  // Best effort: a destructor must not throw, and the temporary file may not even exist any more.
  if (out_.is_open()) out_.close();
  std::remove(temp_path_.c_str());
}

void AtomicFile::commit() {
  if (committed_) throw std::runtime_error("file '" + path_ + "' was already committed");

  // Flush and close first: buffered writes may only fail here (disk full, quota).
  errno = 0;
  out_.flush();
  int err = errno;
  out_.close();  // sets failbit if closing fails; failbit is sticky, so one check covers all writes
  if (err == 0) err = errno;
  if (out_.fail()) {
    std::remove(temp_path_.c_str());
    // A stream reports no reason of its own: the free space tells a full disk apart.
    const std::string note = free_space_note(path_, 0);
    throw std::runtime_error("cannot write '" + path_ + "': " + reason(err) + (note.empty() ? "" : " (" + note + ")"));
  }

  rename_onto(temp_path_, path_);
  committed_ = true;
}

std::string temp_path_beside(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void rename_onto(const std::string& temp_path, const std::string& path) {
  if (std::rename(temp_path.c_str(), path.c_str()) == 0) return;
  const int err = errno;
  std::remove(temp_path.c_str());
  fail("cannot rename '" + temp_path + "' onto", path, err);
}

std::string free_space_note(const std::string& path, std::size_t size) {
  const std::string dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path().string() : ".";
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return "";
  const double free_bytes = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
  const auto in_units = [](double b) {
    char t[32];
    if (b < 1024.0 * 1024.0) std::snprintf(t, sizeof t, "%.0f kB", b / 1024.0);
    else if (b < 1024.0 * 1024.0 * 1024.0) std::snprintf(t, sizeof t, "%.1f MiB", b / (1024.0 * 1024.0));
    else std::snprintf(t, sizeof t, "%.2f GiB", b / (1024.0 * 1024.0 * 1024.0));
    return std::string(t);
  };
  return (size > 0 ? in_units(static_cast<double>(size)) + " to write, " : std::string()) + in_units(free_bytes) +
         " free on the file system of " + dir;
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  // Plain POSIX writes, so that the reason of a failure (a full disk: ENOSPC) is the system's own.
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty path");
  const std::string temp = temp_path_beside(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) fail("cannot create temporary file '" + temp + "' for", path, errno);
  std::size_t done = 0;
  int err = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::remove(temp.c_str());
    const std::string note = free_space_note(path, contents.size());
    throw std::runtime_error("cannot write '" + path + "': " + reason(err) + (note.empty() ? "" : " (" + note + ")"));
  }
  rename_onto(temp, path);
}

bool read_whole_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return true;
}

void ensure_directory(const std::string& dir) {
  if (dir.empty()) return;
  const fs::path target(dir);

  // Name the component that blocks the way rather than report a bare "Not a directory" for the
  // whole path: walk the prefixes from the root down.
  fs::path prefix;
  for (const fs::path& part : target) {
    prefix /= part;
    std::error_code ec;
    const fs::file_status st = fs::status(prefix, ec);
    if (st.type() == fs::file_type::not_found) break;  // everything below is to be created
    if (ec) fail("cannot inspect", prefix.string(), ec.value());
    if (!fs::is_directory(st))
      throw std::runtime_error("cannot create directory '" + dir + "': '" + prefix.string() +
                               "' exists and is not a directory");
  }

  std::error_code ec;
  fs::create_directories(target, ec);
  if (ec) fail("cannot create directory", dir, ec.value());
}

}  // namespace sg
