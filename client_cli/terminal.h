#pragma once
// The terminal side of `coilsim control`: raw mode that is always undone, stop
// signals that never leave the terminal raw, and key decoding (arrow keys
// arrive as escape sequences).
#include <signal.h>
#include <termios.h>

#include <string>
#include <vector>

namespace coilsim::cli {

// Puts the terminal on `fd` in raw mode (no echo, no line buffering, no
// signal keys: Ctrl-C arrives as the byte 0x03; output processing stays on)
// and restores the saved attributes when destroyed. While it exists, a second
// SIGINT / SIGTERM / SIGHUP (the first one only sets StopSignal()) restores
// the terminal from the handler and ends the process at once, so that even a
// hung exit path cannot leave the terminal raw.
class RawTerminal {
 public:
  explicit RawTerminal(int fd);  // ok() says whether raw mode is on
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

 private:
  int fd_;
  bool ok_ = false;
  std::string error_;
  struct termios saved_ = {};
  struct ::sigaction previous_[3] = {};
};

// The signal number of the first SIGINT / SIGTERM / SIGHUP received while a
// RawTerminal exists, or 0.
int StopSignal();

// The columns of the terminal on `fd`, or `fallback` when unknown.
int TerminalColumns(int fd, int fallback);

struct KeyPress {
  enum Kind { kChar, kUp, kDown, kLeft, kRight } kind = kChar;
  char c = 0;  // for kChar: the byte as read (0x03 for Ctrl-C)
};

// Turns the bytes read from a terminal into key presses. Arrow keys are
// "ESC [ A" .. "ESC [ D" (or "ESC O A" .. in application mode); any other
// escape sequence is dropped whole, and a lone ESC is ignored.
class KeyDecoder {
 public:
  std::vector<KeyPress> Feed(const char* bytes, size_t count);

 private:
  int state_ = 0;  // 0 plain, 1 after ESC, 2 inside "ESC [" or "ESC O"
};

}  // namespace coilsim::cli
