#include "apps/sandglass/child_runs.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/io/atomic_file.h"

extern char** environ;

namespace sg::app {

namespace {

// While the runs are in flight, SIGCHLD and the stop signals are blocked and taken one at a time with
// sigwaitinfo(), so that none can slip in between looking at the children and waiting for the next
// event. The destructor restores the signal mask and SIGCHLD's handler.
class SignalGate {
 public:
  SignalGate() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGCHLD);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction now {};
      // An ignored signal (a background job's SIGINT) stays ignored: it must not stop the runs.
      if (sigaction(s, nullptr, &now) == 0 && now.sa_handler != SIG_IGN) sigaddset(&set_, s);
    }
    // SIGCHLD's default action is to discard it; with a handler it stays pending while blocked.
    struct sigaction chld {};
    chld.sa_handler = [](int) {};
    sigemptyset(&chld.sa_mask);
    sigaction(SIGCHLD, &chld, &old_chld_);
    sigprocmask(SIG_BLOCK, &set_, &old_mask_);
  }
  ~SignalGate() {
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
    sigaction(SIGCHLD, &old_chld_, nullptr);
  }
  SignalGate(const SignalGate&) = delete;
  SignalGate& operator=(const SignalGate&) = delete;

  // Waits for the next SIGCHLD or stop signal and returns it, or 0 after a second without one (a
  // SIGCHLD taken by another thread must not leave the runs unattended).
  int wait() const {
    const timespec second{1, 0};
    int s;
    while ((s = sigtimedwait(&set_, nullptr, &second)) < 0 && errno == EINTR) {
    }
    return s < 0 ? 0 : s;
  }
  // The mask the children start with: this process's mask from before the gate.
  const sigset_t& child_mask() const { return old_mask_; }

 private:
  sigset_t set_;
  sigset_t old_mask_;
  struct sigaction old_chld_ {};
};

pid_t spawn(const ChildRun& run, const sigset_t& mask) {
  const int fd = ::open(run.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + run.log + "': " + std::strerror(errno));
  std::vector<std::string> args = run.args;
  args.insert(args.begin(), "sandglass");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&files, fd, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setsigmask(&attr, &mask);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, "/proc/self/exe", &files, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&files);
  ::close(fd);
  if (err != 0)
    throw std::runtime_error("cannot start the run of " + run.name + " (/proc/self/exe): " + std::strerror(err));
  return pid;
}

// "the run of seed 5 failed (exit code 1), see DIR/seed-5.log" and the log's last lines, if any.
std::string failure(const ChildRun& run, int status) {
  std::string how = WIFEXITED(status)
                        ? "exit code " + std::to_string(WEXITSTATUS(status))
                        : "killed by signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status));
  std::string message = "the run of " + run.name + " failed (" + how + "), see " + run.log;
  std::string text;
  if (!read_whole_file(run.log, text)) return message;
  std::vector<std::string> last;  // the last three lines that are not blank, last first
  for (std::size_t end = text.size(); end > 0 && last.size() < 3;) {
    const std::size_t start = text.find_last_of("\r\n", end - 1);
    const std::size_t from = start == std::string::npos ? 0 : start + 1;
    const std::string line = text.substr(from, end - from);
    if (line.find_first_not_of(" \t") != std::string::npos) last.push_back(line.substr(0, 300));
    end = start == std::string::npos ? 0 : start;
  }
  if (!last.empty()) message += ", which ends:";
  for (auto it = last.rbegin(); it != last.rend(); ++it) message += "\n  " + *it;
  return message;
}

struct InFlight {
  pid_t pid;
  std::size_t run;  // index into the runs
};

void stop_all(std::vector<InFlight>& running) {
  for (const InFlight& r : running) ::kill(r.pid, SIGTERM);
  for (const InFlight& r : running)
    while (::waitpid(r.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  running.clear();
}

}  // namespace

void run_children(const std::vector<ChildRun>& runs, std::size_t parallel) {
  if (parallel < 1) throw std::invalid_argument("run_children: parallel must be at least 1");
  int stop_signal = 0;
  {
    SignalGate gate;
    std::vector<InFlight> running;
    std::size_t next = 0;
    try {
      while (next < runs.size() || !running.empty()) {
        while (running.size() < parallel && next < runs.size()) {
          running.push_back({spawn(runs[next], gate.child_mask()), next});
          ++next;
        }
        // Collect the runs that ended, oldest first; the first failure stops the rest.
        bool ended = false;
        for (std::size_t k = 0; k < running.size();) {
          int status = 0;
          const pid_t p = ::waitpid(running[k].pid, &status, WNOHANG);
          if (p == 0) {
            ++k;
            continue;
          }
          const ChildRun& run = runs[running[k].run];
          running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
          ended = true;
          if (p < 0) throw std::runtime_error("cannot wait for the run of " + run.name + ": " + std::strerror(errno));
          if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(failure(run, status));
        }
        if (ended) continue;
        const int s = gate.wait();
        if (s != 0 && s != SIGCHLD) {
          stop_signal = s;
          break;
        }
      }
    } catch (...) {
      stop_all(running);
      throw;
    }
    stop_all(running);  // only after a stop signal is any run left
  }
  if (stop_signal != 0) {
    // End as the signal would have ended this process had it not been waiting for its runs.
    ::signal(stop_signal, SIG_DFL);
    ::raise(stop_signal);
    throw std::runtime_error(std::string("stopped by ") + strsignal(stop_signal));
  }
}

}  // namespace sg::app
