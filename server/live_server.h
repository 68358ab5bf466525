#pragma once
// Live mode: the real-time simulation loop and its DDS endpoints
// (docs/topics.md, docs/server.md).
//
// Threads: DDS listener threads only enqueue (commands, liveliness changes);
// the loop thread drains the queues, checks each command at the CommandGate,
// applies the accepted ones to the controls (and logs them), takes one
// physics step of h, publishes state (every k steps, at least 60 Hz) and
// metrics (about 10 Hz), then sleeps until wall time catches up with
// simulated time. When a step takes longer than h the loop counts an overrun
// and runs late; past 0.1 s behind it re-anchors the pacing (simulated time
// stays step * h and never jumps) and says so in an event.
#include <atomic>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coilsim/dds_profile.h"
#include "server/case_file.h"

namespace coilsim::server {

struct LiveOptions {
  int domain_id = 0;
  std::string session = "default";
  dds::Transport transport = dds::Transport::kLoopback;
  std::vector<std::string> instructors;  // ids allowed the instructor role; empty: any client
  double silence_timeout_s = 2.0;        // s, wall clock; a controller silent this long while moving the coil is stopped (0: never)
  double state_rate_hz = 60.0;           // Hz, minimum state publication rate (in simulated time)
  double metrics_rate_hz = 10.0;         // Hz, wall clock
  double max_lag_s = 0.1;                // s, wall clock; beyond it the pacing re-anchors
  double duration_s = 0.0;               // s, wall clock; stop after this long (0: run until stopped)
  std::string session_log_path;          // empty: no session log
  nlohmann::json case_json;              // the case as loaded (embedded in the session log)
  std::string case_source;               // where it came from ("built-in" or a path)
  std::string case_base_dir = ".";       // folder that the case's relative paths are relative to
  bool print_status = true;              // a status line on stderr every 5 s
};

// Runs until `stop` becomes true (or duration_s passes). Returns 0 after a
// clean shutdown, 4 when the DDS entities or the session log cannot be set up
// (the message is on stderr).
int RunLive(const Case& c, const LiveOptions& options, const std::atomic<bool>& stop);

}  // namespace coilsim::server
