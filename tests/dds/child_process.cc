#include "child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace coilsim::test {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
                           const std::string& stderr_path) {
  if (argv.empty()) {
    error_ = "no program given";
    return;
  }
  std::vector<char*> args;
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const int flags = O_WRONLY | O_CREAT | O_TRUNC;
  if (!stdout_path.empty()) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(), flags, 0644);
  if (!stderr_path.empty()) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(), flags, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error_ = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return;
  }
  pid_ = pid;
}

ChildProcess::~ChildProcess() {
  if (!started() || exit_code_) return;
  if (WaitExit(std::chrono::milliseconds(0))) return;
  kill(pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

std::optional<int> ChildProcess::WaitExit(std::chrono::milliseconds timeout) {
  if (!started() || exit_code_) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (done < 0 && errno != EINTR) {
      exit_code_ = -1;  // not our child any more; nothing left to wait for
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void ChildProcess::Signal(int signal) {
  if (started() && !exit_code_) kill(pid_, signal);
}

RunResult RunProgram(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  static int counter = 0;
  const std::string tag = "run" + std::to_string(++counter);
  const std::string out_path = ScratchPath(tag + ".out");
  const std::string err_path = ScratchPath(tag + ".err");
  RunResult result;
  {
    ChildProcess child(argv, out_path, err_path);
    if (!child.started()) {
      result.err = child.error();
      return result;
    }
    result.exit_code = child.WaitExit(timeout);
  }  // killed here if it did not finish
  result.out = ReadFile(out_path);
  result.err = ReadFile(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return result;
}

namespace {

// This process's scratch directory, made on first use and removed with its
// files when the process ends, unless a test failed (the servers' logs are
// then the evidence), KeepScratch was called or COILSIM_KEEP_SCRATCH is set
// (and not 0).
class ScratchDirectory {
 public:
  ScratchDirectory() {
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path root = (tmp != nullptr && tmp[0] != '\0') ? tmp : "/tmp";
    path_ = root / ("coilsim-test-" + std::to_string(getpid()));
    std::error_code error;
    std::filesystem::create_directories(path_, error);
  }
  ~ScratchDirectory() {
    const char* keep = std::getenv("COILSIM_KEEP_SCRATCH");
    const bool asked = keep != nullptr && keep[0] != '\0' && std::string(keep) != "0";
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    if (failed || asked || kept) {
      std::fprintf(stderr, "scratch files kept in %s\n", path_.c_str());
      return;
    }
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  const std::filesystem::path& path() const { return path_; }
  bool kept = false;  // KeepScratch was called

 private:
  std::filesystem::path path_;
};

ScratchDirectory& Scratch() {
  static ScratchDirectory directory;
  return directory;
}

}  // namespace

std::string ScratchPath(const std::string& tag) { return (Scratch().path() / tag).string(); }

void KeepScratch() { Scratch().kept = true; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace coilsim::test
