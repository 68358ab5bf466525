#include "server/session_log.h"

#include <cmath>
#include <fstream>

#include "physics/step.h"

namespace coilsim::server {

using nlohmann::json;

SessionLog::~SessionLog() { Close(); }

bool SessionLog::Open(const std::string& path, const json& header, std::string* error) {
  Close();
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    *error = "cannot create the session log " + path;
    return false;
  }
  path_ = path;
  if (!Append(header)) {
    *error = "cannot write the session log " + path;
    Close();
    return false;
  }
  return true;
}

bool SessionLog::Append(const json& line) {
  if (file_ == nullptr) return false;
  const std::string text = line.dump() + "\n";
  const bool ok = std::fwrite(text.data(), 1, text.size(), file_) == text.size() && std::fflush(file_) == 0;
  if (!ok) ++failed_writes_;
  return ok;
}

void SessionLog::Close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

json CommandLine(int64_t step, double sim_time_s, const std::string& origin, const std::string& client_id,
                 uint64_t sequence_number, const ControlCommand& command) {
  json line = {{"type", "command"},
               {"step", step},
               {"sim_time_s", sim_time_s},
               {"origin", origin},
               {"client_id", client_id},
               {"sequence_number", sequence_number},
               {"kind", ControlKindName(command.kind)},
               {"value_si", command.value_si}};
  if (command.kind == ControlKind::kTipPose) {
    const auto& p = command.tip.tip_position_m;
    const auto& q = command.tip.tip_orientation;
    line["tip_position_m"] = {p.x(), p.y(), p.z()};
    line["tip_orientation_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  }
  return line;
}

json EndLine(int64_t step, double sim_time_s, int active_coil, const std::vector<physics::Vec3>& nodes_m) {
  json nodes = json::array();
  for (const auto& x : nodes_m) nodes.push_back({x.x(), x.y(), x.z()});
  return {{"type", "end"}, {"step", step}, {"sim_time_s", sim_time_s}, {"active_coil", active_coil}, {"nodes_m", nodes}};
}

namespace {

bool ReadVec(const json& j, size_t n, double* out) {
  if (!j.is_array() || j.size() != n) return false;
  for (size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) return false;
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

bool ParseCommandLine(const json& j, LoggedCommand* out) {
  if (!j.contains("step") || !j["step"].is_number_integer() || !j.contains("kind") || !j["kind"].is_string() ||
      !j.contains("value_si") || !j["value_si"].is_number()) {
    return false;
  }
  out->step = j["step"].get<int64_t>();
  if (out->step < 0 || !ParseControlKind(j["kind"].get<std::string>(), &out->command.kind)) return false;
  out->command.value_si = j["value_si"].get<double>();
  if (!std::isfinite(out->command.value_si)) return false;
  out->origin = j.value("origin", "");
  out->client_id = j.value("client_id", "");
  out->sequence_number = j.value("sequence_number", uint64_t{0});
  if (out->command.kind == ControlKind::kTipPose) {
    double p[3], q[4];
    if (!j.contains("tip_position_m") || !j.contains("tip_orientation_wxyz") || !ReadVec(j["tip_position_m"], 3, p) ||
        !ReadVec(j["tip_orientation_wxyz"], 4, q)) {
      return false;
    }
    out->command.tip.tip_position_m = physics::Vec3(p[0], p[1], p[2]);
    out->command.tip.tip_orientation = physics::Quat(q[0], q[1], q[2], q[3]);
  }
  return true;
}

}  // namespace

bool LoadSessionLog(const std::string& path, SessionRecord* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open the session log " + path;
    return false;
  }
  *out = SessionRecord{};
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // A last line without its newline was being written when the server died.
  in.clear();
  in.seekg(-1, std::ios::end);
  char last = '\n';
  if (in && in.get(last) && last != '\n' && !lines.empty()) lines.pop_back();
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = path + ":" + std::to_string(i + 1) + ": ";
    if (lines[i].empty()) continue;
    const json j = json::parse(lines[i], nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string()) {
      *error = where + "not a session log line";
      return false;
    }
    const std::string type = j["type"].get<std::string>();
    if (i == 0) {
      if (type != "header" || j.value("format", "") != "coilsim-session-log") {
        *error = where + "the first line must be the coilsim-session-log header";
        return false;
      }
      out->header = j;
    } else if (type == "command") {
      LoggedCommand command;
      if (!ParseCommandLine(j, &command)) {
        *error = where + "malformed command line";
        return false;
      }
      if (!out->commands.empty() && command.step < out->commands.back().step) {
        *error = where + "step index goes backwards";
        return false;
      }
      out->commands.push_back(command);
    } else if (type == "end") {
      if (!j.contains("step") || !j["step"].is_number_integer() || !j.contains("nodes_m") || !j["nodes_m"].is_array()) {
        *error = where + "malformed end line";
        return false;
      }
      out->has_end = true;
      out->end_step = j["step"].get<int64_t>();
      out->end_active_coil = j.value("active_coil", 0);
      out->end_nodes_m.clear();
      for (const auto& x : j["nodes_m"]) {
        double v[3];
        if (!ReadVec(x, 3, v)) {
          *error = where + "malformed node position";
          return false;
        }
        out->end_nodes_m.emplace_back(v[0], v[1], v[2]);
      }
    } else {
      *error = where + "unknown line type '" + type + "'";
      return false;
    }
  }
  if (out->header.is_null()) {
    *error = path + " is empty";
    return false;
  }
  return true;
}

bool CaseFromLog(const SessionRecord& record, Case* out, std::string* error) {
  if (!record.header.contains("case_json") || !record.header["case_json"].is_object()) {
    *error = "the session log header has no case_json";
    return false;
  }
  return ParseCase(record.header["case_json"], record.header.value("case_base_dir", "."), out, error);
}

json RunReplay(const Case& c, const SessionRecord& record) {
  json result;
  physics::SimData data;
  std::string error;
  if (!physics::MakeSimData(c.model, c.tip, &data, &error)) {
    result["status"] = "invalid case: " + error;
    return result;
  }
  const double h = c.model.time_step_s;
  if (record.header.contains("time_step_s") && record.header["time_step_s"] != h) {
    result["status"] = "the case's time step differs from the log's";
    return result;
  }
  Controls controls = InitialControls(c.tip);
  const int64_t end_step = record.has_end ? record.end_step
                                          : (record.commands.empty() ? 0 : record.commands.back().step);
  size_t next = 0;
  int64_t refused = 0;
  int64_t jammed_at_end = 0;  // jammed steps in a row up to the last step replayed
  while (true) {
    while (next < record.commands.size() && record.commands[next].step <= data.step) {
      std::string why;
      if (!ApplyControl(c.model, c.tip, record.commands[next].command, &controls, &data, &why)) ++refused;
      ++next;
    }
    if (data.step >= end_step) break;
    // The live loop only steps while not paused, so a logged step index is
    // never reached with the controls paused; ignore the flag here.
    AdvanceControls(c.run.tip_limits, h, &controls);
    physics::Step(c.model, controls.input, &data);
    jammed_at_end = data.stats.status == physics::StepStatus::kJammed ? jammed_at_end + 1 : 0;
  }
  const physics::CoilData& state = data.coils[data.active_coil];
  json nodes = json::array();
  for (const auto& x : state.pose.x_m) nodes.push_back({x.x(), x.y(), x.z()});
  result["steps"] = data.step;
  result["sim_time_s"] = data.time_s;
  result["commands_applied"] = next;
  result["commands_refused"] = refused;
  result["active_coil"] = data.active_coil;
  result["deployed_length_m"] = data.catheter.deployed_length_m;
  result["nodes_m"] = nodes;
  // As in a batch result: the steps that jammed, and of them those in a row
  // up to the end (the coil stuck where the session left it). The status
  // stays about the replay itself: a live session has no end to reach.
  result["jammed_steps"] = data.counters.jammed_steps;
  result["jammed_at_end_steps"] = jammed_at_end;
  if (record.has_end) {
    bool same = record.end_active_coil == data.active_coil && record.end_nodes_m.size() == state.pose.x_m.size();
    double max_diff = 0.0;
    for (size_t i = 0; same && i < state.pose.x_m.size(); ++i) {
      max_diff = std::max(max_diff, (record.end_nodes_m[i] - state.pose.x_m[i]).cwiseAbs().maxCoeff());
    }
    same = same && max_diff == 0.0;
    result["matches_live"] = same;
    result["max_node_difference_m"] = max_diff;
  }
  result["status"] = "ok";
  return result;
}

}  // namespace coilsim::server
