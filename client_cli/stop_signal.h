#pragma once
// SIGINT / SIGTERM turned into a flag that a subcommand's loop polls; the
// previous handlers come back when the object goes away.
#include <csignal>

namespace coilsim::cli {

inline volatile std::sig_atomic_t g_stop_requested = 0;
extern "C" inline void RequestStop(int) { g_stop_requested = 1; }

class StopOnSignal {
 public:
  StopOnSignal() {
    g_stop_requested = 0;
    struct sigaction action = {};
    action.sa_handler = RequestStop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  bool requested() const { return g_stop_requested != 0; }

 private:
  struct sigaction previous_int_ = {};
  struct sigaction previous_term_ = {};
};

}  // namespace coilsim::cli
