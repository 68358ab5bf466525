#pragma once
// A child process started by a test (posix_spawn), with bounded waits. The
// destructor kills (SIGKILL) and reaps the child only if it is still running,
// so a failing test never leaves its own child behind.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace coilsim::test {

class ChildProcess {
 public:
  // Starts argv[0] (a path) with `argv`. stdout / stderr go to the given files,
  // or are inherited when the path is empty.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path = "",
                        const std::string& stderr_path = "");
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  const std::string& error() const { return error_; }  // why it did not start
  pid_t pid() const { return pid_; }

  // The exit code if the child ends within `timeout` (128 + signal number when
  // a signal ended it), or nullopt while it is still running.
  std::optional<int> WaitExit(std::chrono::milliseconds timeout);
  // Sends `signal` to the child if it is still running.
  void Signal(int signal);

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string error_;
};

struct RunResult {
  std::optional<int> exit_code;  // nullopt: killed after the timeout
  std::string out;               // stdout
  std::string err;               // stderr
};

// Runs a program to completion (at most `timeout`), capturing its output.
RunResult RunProgram(const std::vector<std::string>& argv, std::chrono::milliseconds timeout);

// A path for a scratch file, unique to this process and `tag`: in a
// directory of this process's own (TMPDIR or /tmp, coilsim-test-<pid>),
// removed at exit unless a test failed, KeepScratch was called or
// COILSIM_KEEP_SCRATCH is set (and not 0).
std::string ScratchPath(const std::string& tag);
// Keeps this process's scratch files at exit (a program without gtest
// tests that failed).
void KeepScratch();
std::string ReadFile(const std::string& path);

}  // namespace coilsim::test
