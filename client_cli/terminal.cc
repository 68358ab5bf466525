#include "terminal.h"

#include <signal.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace coilsim::cli {
namespace {

constexpr int kStopSignals[3] = {SIGINT, SIGTERM, SIGHUP};

// Shared with the signal handler (set before the handler is installed).
volatile std::sig_atomic_t g_stop_signal = 0;
struct termios g_saved_attributes;
volatile std::sig_atomic_t g_saved_fd = -1;

extern "C" void OnStopSignal(int signal_number) {
  if (g_stop_signal != 0 && g_saved_fd >= 0) {
    // Second signal: the main thread did not get out in time. tcsetattr and
    // _exit are async-signal-safe.
    tcsetattr(g_saved_fd, TCSANOW, &g_saved_attributes);
    _exit(128 + signal_number);
  }
  g_stop_signal = signal_number;
}

}  // namespace

RawTerminal::RawTerminal(int fd) : fd_(fd) {
  if (tcgetattr(fd_, &saved_) != 0) {
    error_ = std::string("cannot read the terminal attributes: ") + std::strerror(errno);
    return;
  }
  g_saved_attributes = saved_;
  g_saved_fd = fd_;
  g_stop_signal = 0;
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &action, &previous_[i]);

  struct termios raw = saved_;
  raw.c_lflag &= static_cast<tcflag_t>(~(ECHO | ICANON | ISIG | IEXTEN));
  raw.c_iflag &= static_cast<tcflag_t>(~(IXON | ICRNL | INLCR | IGNCR));
  raw.c_cc[VMIN] = 1;
  raw.c_cc[VTIME] = 0;
  if (tcsetattr(fd_, TCSANOW, &raw) != 0) {
    error_ = std::string("cannot put the terminal in raw mode: ") + std::strerror(errno);
    tcsetattr(fd_, TCSANOW, &saved_);
    return;
  }
  ok_ = true;
}

RawTerminal::~RawTerminal() {
  tcsetattr(fd_, TCSANOW, &saved_);  // also after a failed raw switch: harmless
  g_saved_fd = -1;
  for (int i = 0; i < 3; ++i) sigaction(kStopSignals[i], &previous_[i], nullptr);
}

int StopSignal() { return static_cast<int>(g_stop_signal); }

int TerminalColumns(int fd, int fallback) {
  struct winsize size = {};
  if (ioctl(fd, TIOCGWINSZ, &size) != 0 || size.ws_col == 0) return fallback;
  return size.ws_col;
}

std::vector<KeyPress> KeyDecoder::Feed(const char* bytes, size_t count) {
  std::vector<KeyPress> keys;
  for (size_t i = 0; i < count; ++i) {
    const char b = bytes[i];
    if (state_ == 1) {
      if (b == '[' || b == 'O') {
        state_ = 2;
        continue;
      }
      state_ = 0;  // a lone ESC: ignored; the byte is a key of its own
    } else if (state_ == 2) {
      if (b >= 0x40 && b <= 0x7e) {  // the final byte of the sequence
        state_ = 0;
        KeyPress key;
        switch (b) {
          case 'A': key.kind = KeyPress::kUp; break;
          case 'B': key.kind = KeyPress::kDown; break;
          case 'C': key.kind = KeyPress::kRight; break;
          case 'D': key.kind = KeyPress::kLeft; break;
          default: continue;  // another function key: dropped
        }
        keys.push_back(key);
      }
      continue;  // parameter bytes (digits, ';')
    }
    if (b == 0x1b) {
      state_ = 1;
      continue;
    }
    KeyPress key;
    key.c = b;
    keys.push_back(key);
  }
  return keys;
}

}  // namespace coilsim::cli
