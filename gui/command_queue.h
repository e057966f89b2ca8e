// A queue of commands from the user interface to the simulation (after MuJoCo's simulate: GUI actions
// are recorded and applied at a sync point between steps, never mid-step). Any thread may push; the
// thread that owns the simulation takes everything queued at once, between steps, and applies it in
// the order it was pushed.
#pragma once

#include <mutex>
#include <utility>
#include <vector>

namespace sg::gui {

template <class Command>
class CommandQueue {
 public:
  void push(Command c) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(std::move(c));
  }
  // Everything pushed since the last call, oldest first; the queue is empty afterwards.
  std::vector<Command> take_all() {
    std::vector<Command> out;
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(pending_);
    return out;
  }
  bool empty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.empty();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Command> pending_;
};

}  // namespace sg::gui
