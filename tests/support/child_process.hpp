#pragma once
// A child process for the integration tests (the mock robot, the service): started with posix_spawn,
// stdout and stderr into a log file, signalled and waited for with a timeout. The destructor kills a
// child that is still running (SIGKILL), so a failing test never leaves one behind.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace plumbline::testing {

class ChildProcess {
 public:
  /// Starts `argv[0]` (a path) with `argv`; output goes to `log_file` (appended).
  ChildProcess(std::vector<std::string> argv, std::string log_file);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int signo) const;
  /// Waits for the exit; the exit status (128 + signal for a signalled child), or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  bool running();
  /// The log so far.
  std::string log() const;
  const std::string& log_file() const { return log_file_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string log_file_;
};

}  // namespace plumbline::testing
