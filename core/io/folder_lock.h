// One writer per output folder: a run holds an exclusive lock (flock(2)) on DIR/.sandglass.lock while
// it writes there, so that a second run into the same folder is refused instead of mixing its files
// with the first's. The lock goes with the process, however it ends (SIGKILL included); the file
// stays and holds the pid of the last holder.
#pragma once

#include <string>

namespace sg {

class FolderLock {
 public:
  // Creates `dir` if needed and takes the lock. Throws std::runtime_error naming the folder when it
  // cannot be written (which is also the check that a run can write its outputs, made before it
  // steps) or when another process holds the lock (with that process's pid).
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static const char* file_name() { return ".sandglass.lock"; }

 private:
  int fd_ = -1;
};

}  // namespace sg
