// `coilsim control` in a pseudo-terminal: key presses drive a live server,
// the status line follows, and every way out leaves the terminal sane.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "server_fixture.h"
#include "terminal.h"
#include "test_env.h"

namespace coilsim::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr int kDefaultDomain = 175;

// A program on the slave side of a pty (forkpty). The test keeps its own
// descriptor of the slave open, to read the terminal attributes after the
// program has gone. The destructor kills (SIGKILL) and reaps the child if it
// is still running.
class PtyChild {
 public:
  explicit PtyChild(const std::vector<std::string>& argv) {
    struct winsize size = {};
    size.ws_row = 24;
    size.ws_col = 250;  // wide enough for the whole status line
    pid_ = forkpty(&master_, nullptr, nullptr, &size);
    if (pid_ == 0) {
      std::vector<char*> args;
      for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    if (pid_ < 0) return;
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    slave_ = open(ptsname(master_), O_RDWR | O_NOCTTY);
  }
  ~PtyChild() {
    if (pid_ > 0 && !exit_code_) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    if (slave_ >= 0) close(slave_);
    if (master_ >= 0) close(master_);
  }
  PtyChild(const PtyChild&) = delete;
  PtyChild& operator=(const PtyChild&) = delete;

  bool started() const { return pid_ > 0 && slave_ >= 0; }
  pid_t pid() const { return pid_; }
  const std::string& output() const { return output_; }

  // Reads what the program wrote so far.
  void Pump() {
    char buffer[4096];
    while (true) {
      const ssize_t n = read(master_, buffer, sizeof(buffer));
      if (n <= 0) break;
      output_.append(buffer, static_cast<size_t>(n));
    }
  }
  // Waits until `pred(output())` holds.
  template <typename Pred>
  bool WaitFor(Pred pred, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      Pump();
      if (pred(output_)) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    Pump();
    return pred(output_);
  }
  bool WaitForText(const std::string& text, milliseconds timeout) {
    return WaitFor([&](const std::string& out) { return out.find(text) != std::string::npos; }, timeout);
  }
  void Type(const std::string& keys) { ASSERT_EQ(write(master_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size())); }

  std::optional<int> WaitExit(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!exit_code_ && Clock::now() < deadline) {
      Pump();
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      } else {
        std::this_thread::sleep_for(milliseconds(5));
      }
    }
    Pump();
    return exit_code_;
  }

  struct termios Attributes() const {
    struct termios t = {};
    tcgetattr(slave_, &t);
    return t;
  }

 private:
  pid_t pid_ = -1;
  int master_ = -1;
  int slave_ = -1;
  std::string output_;
  std::optional<int> exit_code_;
};

// The local flags of a fresh pty (what forkpty gave the program at its start).
tcflag_t DefaultPtyLocalFlags() {
  struct termios t = {};
  int master = -1, slave = -1;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return 0;
  tcgetattr(slave, &t);
  close(master);
  close(slave);
  return t.c_lflag;
}

bool Sane(const struct termios& t) {
  return (t.c_lflag & ICANON) != 0 && (t.c_lflag & ECHO) != 0 && (t.c_lflag & ISIG) != 0;
}

// Every deployed length (mm) shown by the status lines in `out`, in order.
std::vector<double> DeployedLengthsMm(const std::string& out) {
  static const std::regex pattern("deployed ([0-9.]+)/");
  std::vector<double> lengths;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), pattern); it != std::sregex_iterator(); ++it) {
    lengths.push_back(std::atof((*it)[1].str().c_str()));
  }
  return lengths;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

class ControlTtyTest : public ServerPerTest {
 protected:
  ControlTtyTest() : ServerPerTest(kDefaultDomain) {}
  std::vector<std::string> ControlArgs(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {COILSIM_CLI_PATH, "control", "--domain", domain_, "--session", session_,
                                     "--client-id", "tty-" + session_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }
};

TEST_F(ControlTtyTest, PushKeyDeploysTheCoilAndCtrlCLeavesTheTerminalSane) {
  StartServer();
  PtyChild control(ControlArgs());
  ASSERT_TRUE(control.started());
  ASSERT_TRUE(Sane(control.Attributes()));
  ASSERT_TRUE(control.WaitForText("in control (operator)", milliseconds(10000))) << control.output();
  const struct termios raw = control.Attributes();
  EXPECT_EQ(raw.c_lflag & (ICANON | ECHO | ISIG), 0u) << "raw mode while running";

  // Refresh rate of the status line, over 1 s of wall time.
  control.Pump();
  const size_t before = Count(control.output(), "\x1b[K");
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(milliseconds(1000));
  control.Pump();
  const double rate_hz = static_cast<double>(Count(control.output(), "\x1b[K") - before) /
                         std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("status line: %.1f redraws per second\n", rate_hz);
  EXPECT_GE(rate_hz, 5.0);

  const size_t shown_before_push = DeployedLengthsMm(control.output()).size();
  ASSERT_GT(shown_before_push, 0u);
  EXPECT_EQ(DeployedLengthsMm(control.output()).back(), 0.0);
  control.Type("wwwww");  // 5 mm/s
  ASSERT_TRUE(control.WaitForText("push +5.0 mm/s", milliseconds(3000))) << control.output();
  // 12 mm at 5 mm/s takes 2.4 s: longer than the server's 2 s silence
  // deadman, so this also needs the client's keep-alive.
  const bool grew = control.WaitFor(
      [](const std::string& out) {
        const auto lengths = DeployedLengthsMm(out);
        return !lengths.empty() && lengths.back() >= 12.0;
      },
      milliseconds(10000));  // 2.4 s of simulated time; slower when the machine is loaded
  const std::vector<double> lengths = DeployedLengthsMm(control.output());
  ASSERT_TRUE(grew) << "deployed length did not reach 12 mm; last shown " << lengths.back() << " mm";
  for (size_t i = shown_before_push + 1; i < lengths.size(); ++i) EXPECT_GE(lengths[i], lengths[i - 1]) << i;
  EXPECT_EQ(control.output().find("REASON_DEADMAN"), std::string::npos) << "keep-alive missing";

  control.Type("\x03");
  EXPECT_EQ(control.WaitExit(milliseconds(5000)), 0) << control.output();
  const struct termios after = control.Attributes();
  EXPECT_TRUE(Sane(after)) << "ICANON, ECHO and ISIG must be set again";
  EXPECT_EQ(after.c_lflag, DefaultPtyLocalFlags()) << "exactly the attributes before the start";
}

TEST_F(ControlTtyTest, RejectedPushIsShownWithItsReasonAndQQuits) {
  StartServer();
  PtyChild control(ControlArgs({"--speed-step-mm-per-s", "30"}));
  ASSERT_TRUE(control.started());
  ASSERT_TRUE(control.WaitForText("in control (operator)", milliseconds(10000))) << control.output();
  control.Type("w");
  ASSERT_TRUE(control.WaitForText("push +30.0 mm/s", milliseconds(3000)));
  control.Type("w");  // 60 mm/s: above the case's 50 mm/s limit
  ASSERT_TRUE(control.WaitForText("last rejected: push +60.0 mm/s: REASON_OUT_OF_RANGE", milliseconds(3000)))
      << control.output();
  // The shown speed goes back to the one the server has.
  const size_t rejected_at = control.output().find("last rejected: push +60.0");
  ASSERT_TRUE(control.WaitFor(
      [&](const std::string& out) { return out.find("push +30.0 mm/s", rejected_at) != std::string::npos; },
      milliseconds(2000)));
  control.Type("x");
  ASSERT_TRUE(control.WaitForText("press X (capital)", milliseconds(2000)));
  control.Type(" q");
  EXPECT_EQ(control.WaitExit(milliseconds(5000)), 0) << control.output();
  EXPECT_TRUE(Sane(control.Attributes()));
}

TEST_F(ControlTtyTest, StopSignalsLeaveTheTerminalSane) {
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    PtyChild control(ControlArgs());  // no server: it waits for one
    ASSERT_TRUE(control.started());
    ASSERT_TRUE(control.WaitForText("waiting for a server", milliseconds(5000))) << control.output();
    EXPECT_EQ(control.Attributes().c_lflag & ICANON, 0u);
    kill(control.pid(), signal_number);
    EXPECT_EQ(control.WaitExit(milliseconds(5000)), 0) << "signal " << signal_number << "\n" << control.output();
    EXPECT_TRUE(Sane(control.Attributes())) << "signal " << signal_number;
  }
}

TEST_F(ControlTtyTest, WithoutATerminalItRefusesWithExitCode2) {
  const std::string command = std::string("exec '") + COILSIM_CLI_PATH + "' control --domain " + domain_ +
                              " --session " + session_ + " < /dev/null";
  const RunResult run = RunProgram({"/bin/sh", "-c", command}, milliseconds(10000));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("not a terminal"), std::string::npos) << run.err;
}

TEST(KeyDecoderTest, ArrowKeysAndPlainBytes) {
  cli::KeyDecoder decoder;
  const std::string bytes = "w\x1b[A\x1b[B\x1bOC\x1b[D\x1b[5~q\x03";
  const auto keys = decoder.Feed(bytes.data(), bytes.size());
  ASSERT_EQ(keys.size(), 7u);
  EXPECT_EQ(keys[0].c, 'w');
  EXPECT_EQ(keys[1].kind, cli::KeyPress::kUp);
  EXPECT_EQ(keys[2].kind, cli::KeyPress::kDown);
  EXPECT_EQ(keys[3].kind, cli::KeyPress::kRight);
  EXPECT_EQ(keys[4].kind, cli::KeyPress::kLeft);  // then "ESC [ 5 ~" (page up) is dropped whole
  EXPECT_EQ(keys[5].c, 'q');
  EXPECT_EQ(keys[6].c, 0x03);
  // A sequence split across reads.
  const auto first = decoder.Feed("\x1b", 1);
  const auto second = decoder.Feed("[A", 2);
  EXPECT_TRUE(first.empty());
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].kind, cli::KeyPress::kUp);
}

}  // namespace
}  // namespace coilsim::test
