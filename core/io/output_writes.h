// The files of one output step (a run's end, a study's report), each written on its own: a file that
// cannot be written (a full disk, a name the file system refuses) is noted and the others are still
// written, so that one failure never discards the rest of a finished run.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sg {

// What finish() throws: every file that could not be written, with its reason, one a line.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(std::vector<std::string> failures);
  const std::vector<std::string>& failures() const { return failures_; }

 private:
  std::vector<std::string> failures_;
};

class OutputWrites {
 public:
  // Runs `write`; a std::exception it throws (an OutputError's lines, or one message naming the file)
  // is kept. `what` names the output for a message without a path of its own ("summary.json").
  void attempt(const std::string& what, const std::function<void()>& write);
  bool failed() const { return !failures_.empty(); }
  const std::vector<std::string>& failures() const { return failures_; }
  // Throws OutputError when an attempt failed.
  void finish() const;

 private:
  std::vector<std::string> failures_;
};

}  // namespace sg
