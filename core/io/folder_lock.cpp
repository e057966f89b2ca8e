#include "core/io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace sg {

FolderLock::FolderLock(const std::string& dir) {
  ensure_directory(dir);
  const std::string path = (dir.empty() ? std::string(".") : dir) + "/" + file_name();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot write into the output folder " + dir + " (" + path + ": " + std::strerror(errno) +
                             ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::runtime_error("the output folder " + dir + " is in use by another run" +
                               (n > 0 ? " (process " + std::string(pid, static_cast<std::size_t>(n)) + ")" : "") +
                               "; wait for it to end, or give another --out");
    throw std::runtime_error("cannot lock the output folder " + dir + " (" + path + ": " + std::strerror(err) + ")");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot write into the output folder " + dir + " (" + path + ": " + std::strerror(err) +
                             ")");
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace sg
