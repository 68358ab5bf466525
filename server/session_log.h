#pragma once
// The session log of a live run: one JSON object per line (JSON Lines),
// written and flushed as it goes, so that a crash of the server loses at most
// the line being written. Lines (docs/session-log.md):
//   {"type":"header", "format":"coilsim-session-log", "version":1, "session", "case",
//    "case_source", "case_json", "time_step_s", "started_utc"}
//   {"type":"command", "step", "sim_time_s", "origin", "client_id", "sequence_number",
//    "kind", "value_si", "tip_position_m", "tip_orientation_wxyz"}
//       every control the simulation applied, before the physics step `step`
//       (the index of the next step); origin "client" or "server" (the
//       server's own stops: deadman, control released, taken by an instructor)
//   {"type":"end", "step", "sim_time_s", "active_coil", "nodes_m"}
//       written at a clean shutdown: the final node positions, to 17
//       significant digits (a double reads back bit for bit)
// Replaying the commands at their step indices (RunReplay) reproduces the
// run exactly: the controls are the only input of the simulation.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/case_file.h"
#include "server/gesture.h"

namespace coilsim::server {

class SessionLog {
 public:
  SessionLog() = default;
  ~SessionLog();
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;

  // Creates (truncates) `path` and writes the header line.
  bool Open(const std::string& path, const nlohmann::json& header, std::string* error);
  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

  // Appends one line and flushes it to the operating system. Returns false
  // (and counts it) when the write fails; the run goes on.
  bool Append(const nlohmann::json& line);
  int64_t failed_writes() const { return failed_writes_; }
  void Close();

 private:
  FILE* file_ = nullptr;
  std::string path_;
  int64_t failed_writes_ = 0;
};

struct LoggedCommand {
  int64_t step = 0;  // 1, applied before this step
  std::string origin, client_id;
  uint64_t sequence_number = 0;
  ControlCommand command;
};

struct SessionRecord {
  nlohmann::json header;
  std::vector<LoggedCommand> commands;
  bool has_end = false;
  int64_t end_step = 0;
  int end_active_coil = 0;
  std::vector<physics::Vec3> end_nodes_m;  // m
};

nlohmann::json CommandLine(int64_t step, double sim_time_s, const std::string& origin, const std::string& client_id,
                           uint64_t sequence_number, const ControlCommand& command);
nlohmann::json EndLine(int64_t step, double sim_time_s, int active_coil, const std::vector<physics::Vec3>& nodes_m);

// Reads a session log; a truncated last line (a crash while writing) is
// ignored, any other malformed line is an error naming its line number.
bool LoadSessionLog(const std::string& path, SessionRecord* out, std::string* error);

// The case a log was recorded with (its header embeds the case JSON).
bool CaseFromLog(const SessionRecord& record, Case* out, std::string* error);

// Replays the logged commands in lockstep: before step k, the commands logged
// at step k, in their order; runs up to the end step (or the last command's
// step when the log has no end line). Result: steps, final nodes, and
// "matches_live" (bit for bit) when the log has an end line.
nlohmann::json RunReplay(const Case& c, const SessionRecord& record);

}  // namespace coilsim::server
