// Atomic file output: a reader (ParaView watching a snapshot folder, a script polling a CSV) sees
// either the old file or the complete new one, never a half-written file, even when the simulation
// is killed mid-write.
//
// The content goes to a temporary file `<path>.tmp.<pid>` in the same directory (so the final
// rename stays on one file system, where POSIX rename() is atomic) and is renamed onto `path` on
// commit().
// This protects against a crash of the process, not against a power loss: the data is not fsync'ed,
// which would cost far more than a snapshot is worth.
//
// Every failure throws std::runtime_error with the path and the system's reason (strerror).
#pragma once

#include <fstream>
#include <ostream>
#include <string>

namespace sg {

class AtomicFile {
 public:
  // Opens the temporary file next to `path` (binary mode, truncated). Throws if it cannot be
  // created, e.g. the directory is missing or not writable.
  explicit AtomicFile(const std::string& path);
  // Removes the temporary file unless commit() succeeded; the file at `path` is left untouched.
  ~AtomicFile();

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write the content. Valid until commit().
  std::ostream& stream() { return out_; }

  // Flushes and closes the temporary file, checks that every write succeeded and renames it onto
  // `path`, replacing any file there. On failure the temporary file is removed and `path` keeps its
  // old content. May be called once.
  void commit();

  const std::string& path() const { return path_; }
  // The temporary file, `<path>.tmp.<pid>`: one writer per path per process at a time.
  const std::string& temp_path() const { return temp_path_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// The temporary file beside `path` that AtomicFile (and any other atomic writer, such as the movie
// encoder, which writes through its own file I/O) fills before the rename: `<path>.tmp.<pid>`.
std::string temp_path_beside(const std::string& path);

// Renames `temp_path` onto `path`, replacing any file there; on failure removes `temp_path` and throws
// std::runtime_error naming both paths and the system's reason.
void rename_onto(const std::string& temp_path, const std::string& path);

// Writes `contents` (bytes, no newline translation) to `path` atomically, as AtomicFile does. A failure
// names the file, the system's reason and, for a full disk, the bytes to write and the space free.
void write_file_atomically(const std::string& path, const std::string& contents);

// "1.2 MiB to write, 12 kB free on the file system of DIR" for `size` bytes into `path`'s folder
// (statvfs); "" when the folder cannot be inspected.
std::string free_space_note(const std::string& path, std::size_t size);

// The whole file, bytes as they are, into `text`; false (text untouched, errno set) when it cannot be
// opened. The counterpart of write_file_atomically for the readers of small text files.
bool read_whole_file(const std::string& path, std::string& text);

// Creates `dir` and any missing parents; does nothing if it already is a directory. Throws
// std::runtime_error naming the offending path when a file (not a directory) is in the way or the
// directory cannot be created. An empty string means the current directory and is accepted.
void ensure_directory(const std::string& dir);

}  // namespace sg
