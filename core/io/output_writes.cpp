#include "core/io/output_writes.h"

namespace sg {

namespace {
std::string joined(const std::vector<std::string>& lines) {
  std::string text = std::to_string(lines.size()) + (lines.size() == 1 ? " output" : " outputs") +
                     " not written (the others were):";
  for (const std::string& l : lines) text += "\n  " + l;
  return text;
}
}  // namespace

OutputError::OutputError(std::vector<std::string> failures)
    : std::runtime_error(joined(failures)), failures_(std::move(failures)) {}

void OutputWrites::attempt(const std::string& what, const std::function<void()>& write) {
  try {
    write();
  } catch (const OutputError& e) {
    failures_.insert(failures_.end(), e.failures().begin(), e.failures().end());
  } catch (const std::exception& e) {
    const std::string why = e.what();
    failures_.push_back(why.find(what) == std::string::npos ? what + ": " + why : why);
  }
}

void OutputWrites::finish() const {
  if (!failures_.empty()) throw OutputError(failures_);
}

}  // namespace sg
