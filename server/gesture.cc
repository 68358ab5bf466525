#include "server/gesture.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>

#include <nlohmann/json.hpp>

#include "server/case_file.h"

namespace coilsim::server {

using nlohmann::json;
using physics::Vec3;

bool ApplyControl(const physics::SimModel& model, const physics::CatheterPose& initial_tip,
                  const ControlCommand& command, Controls* controls, physics::SimData* data, std::string* why) {
  physics::StepInput& in = controls->input;
  switch (command.kind) {
    case ControlKind::kPushSpeed:
      in.feed = physics::FeedMode::kSpeed;
      in.push_speed_m_per_s = command.value_si;
      return true;
    case ControlKind::kTargetLength:
      in.feed = physics::FeedMode::kTargetLength;
      in.target_length_m = command.value_si;
      return true;
    case ControlKind::kRotationRate:
      in.rotation_rate_rad_per_s = command.value_si;
      return true;
    case ControlKind::kTipPose:
      controls->tip_target = command.tip;
      controls->tip_target.tip_orientation.normalize();
      return true;
    case ControlKind::kStopMotion:
      in.feed = physics::FeedMode::kSpeed;
      in.push_speed_m_per_s = 0.0;
      in.rotation_rate_rad_per_s = 0.0;
      controls->tip_target = in.tip_pose;
      return true;
    case ControlKind::kPause:
      controls->paused = true;
      return true;
    case ControlKind::kResume:
      controls->paused = false;
      return true;
    case ControlKind::kReset: {
      // The coil goes back into the catheter; simulated time, the step
      // count and the failure counters go on (they describe the session).
      const double time_s = data->time_s;
      const int64_t step = data->step;
      const physics::SimCounters counters = data->counters;
      std::string error;
      if (!physics::MakeSimData(model, initial_tip, data, &error)) {
        *why = error;
        return false;
      }
      data->time_s = time_s;
      data->step = step;
      data->counters = counters;
      *controls = InitialControls(initial_tip);
      return true;
    }
    case ControlKind::kDetach:
      if (data->coils[data->active_coil].detached) {
        *why = "the active coil is already detached";
        return false;
      }
      if (data->catheter.deployed_length_m < model.coils[data->active_coil].length_m - 1e-9) {
        *why = "the coil can only be detached once fully deployed";
        return false;
      }
      data->coils[data->active_coil].detached = true;
      in.push_speed_m_per_s = 0.0;
      in.feed = physics::FeedMode::kSpeed;
      return true;
    case ControlKind::kNextCoil:
      if (data->active_coil + 1 >= static_cast<int>(model.coils.size())) {
        *why = "no coil left in the case's sequence";
        return false;
      }
      if (!data->coils[data->active_coil].detached) {
        *why = "detach the active coil before loading the next one";
        return false;
      }
      physics::LoadCoil(model, data->active_coil + 1, data);
      in.push_speed_m_per_s = 0.0;
      in.feed = physics::FeedMode::kSpeed;
      return true;
  }
  *why = "unknown command";
  return false;
}

namespace {
constexpr ControlKind kAllKinds[] = {ControlKind::kPushSpeed, ControlKind::kTargetLength, ControlKind::kRotationRate,
                                     ControlKind::kTipPose,   ControlKind::kPause,        ControlKind::kResume,
                                     ControlKind::kReset,     ControlKind::kNextCoil,     ControlKind::kDetach,
                                     ControlKind::kStopMotion};
}  // namespace

const char* ControlKindName(ControlKind kind) {
  switch (kind) {
    case ControlKind::kPushSpeed: return "push_speed";
    case ControlKind::kTargetLength: return "target_length";
    case ControlKind::kRotationRate: return "rotation_rate";
    case ControlKind::kTipPose: return "tip_pose";
    case ControlKind::kPause: return "pause";
    case ControlKind::kResume: return "resume";
    case ControlKind::kReset: return "reset";
    case ControlKind::kNextCoil: return "next_coil";
    case ControlKind::kDetach: return "detach";
    case ControlKind::kStopMotion: return "stop_motion";
  }
  return "unknown";
}

bool ParseControlKind(const std::string& name, ControlKind* out) {
  for (ControlKind kind : kAllKinds) {
    if (name == ControlKindName(kind)) {
      *out = kind;
      return true;
    }
  }
  return false;
}

Controls InitialControls(const physics::CatheterPose& tip) {
  Controls controls;
  controls.input.tip_pose = tip;
  controls.tip_target = tip;
  return controls;
}

void AdvanceControls(const TipLimits& limits, double time_step_s, Controls* controls) {
  physics::CatheterPose& now = controls->input.tip_pose;
  const physics::CatheterPose& target = controls->tip_target;
  const Vec3 d = target.tip_position_m - now.tip_position_m;
  const double step_m = limits.max_speed_m_per_s * time_step_s;
  const double dist_m = d.norm();
  now.tip_position_m = dist_m <= step_m ? target.tip_position_m : Vec3(now.tip_position_m + (step_m / dist_m) * d);
  const double angle_rad = now.tip_orientation.angularDistance(target.tip_orientation);
  const double step_rad = limits.max_rate_rad_per_s * time_step_s;
  if (angle_rad <= step_rad) {
    now.tip_orientation = target.tip_orientation;
  } else {
    now.tip_orientation = now.tip_orientation.slerp(step_rad / angle_rad, target.tip_orientation).normalized();
  }
}

bool ControlsMoving(const Controls& controls, double deployed_length_m) {
  const physics::StepInput& in = controls.input;
  const bool feeding = in.feed == physics::FeedMode::kSpeed ? in.push_speed_m_per_s != 0.0
                                                            : std::abs(in.target_length_m - deployed_length_m) > 1e-9;
  const bool tip_moving = !controls.tip_target.tip_position_m.isApprox(in.tip_pose.tip_position_m, 0.0) ||
                          controls.tip_target.tip_orientation.angularDistance(in.tip_pose.tip_orientation) > 0.0;
  return feeding || in.rotation_rate_rad_per_s != 0.0 || tip_moving;
}

namespace {

bool Number(const json& j, const char* key, double* out) {
  if (!j.contains(key) || !j[key].is_number()) return false;
  *out = j[key].get<double>();
  return std::isfinite(*out);
}

bool Vector(const json& j, const char* key, Vec3* out) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!j[key][i].is_number()) return false;
    (*out)[i] = j[key][i].get<double>();
  }
  return out->allFinite();
}

}  // namespace

bool ParseGesture(const json& j, std::vector<TimedCommand>* out, std::string* error) {
  out->clear();
  if (!j.is_object() || !j.contains("commands") || !j["commands"].is_array()) {
    *error = "a gesture must be an object with a \"commands\" array";
    return false;
  }
  for (size_t i = 0; i < j["commands"].size(); ++i) {
    const json& c = j["commands"][i];
    const std::string where = "commands[" + std::to_string(i) + "]";
    TimedCommand tc;
    if (!c.is_object() || !Number(c, "t_s", &tc.time_s) || tc.time_s < 0.0) {
      *error = where + ".t_s must be a number >= 0";
      return false;
    }
    if (!c.contains("kind") || !c["kind"].is_string()) {
      *error = where + ".kind must be a string";
      return false;
    }
    const std::string kind = c["kind"].get<std::string>();
    double v = 0.0;
    ControlCommand& cmd = tc.command;
    if (kind == "push" || kind == "pull") {
      if (!Number(c, "speed_mm_per_s", &v) || v < 0.0) {
        *error = where + ".speed_mm_per_s must be a number >= 0";
        return false;
      }
      cmd.kind = ControlKind::kPushSpeed;
      cmd.value_si = (kind == "push" ? 1e-3 : -1e-3) * v;
    } else if (kind == "stop") {
      cmd.kind = ControlKind::kPushSpeed;
      cmd.value_si = 0.0;
    } else if (kind == "target") {
      if (!Number(c, "length_mm", &v) || v < 0.0) {
        *error = where + ".length_mm must be a number >= 0";
        return false;
      }
      cmd.kind = ControlKind::kTargetLength;
      cmd.value_si = 1e-3 * v;
    } else if (kind == "rotate") {
      if (!Number(c, "rate_deg_per_s", &v)) {
        *error = where + ".rate_deg_per_s must be a number";
        return false;
      }
      cmd.kind = ControlKind::kRotationRate;
      cmd.value_si = v * M_PI / 180.0;
    } else if (kind == "tip") {
      Vec3 p, d;
      if (!Vector(c, "position_mm", &p) || !Vector(c, "direction", &d) || !std::isfinite(d.norm()) ||
          d.norm() < 1e-12) {
        *error = where + " needs position_mm [x,y,z] and a non-zero direction [x,y,z]";
        return false;
      }
      cmd.kind = ControlKind::kTipPose;
      cmd.tip = TipPose(1e-3 * p, d);
    } else if (kind == "pause") {
      cmd.kind = ControlKind::kPause;
    } else if (kind == "resume") {
      cmd.kind = ControlKind::kResume;
    } else if (kind == "reset") {
      cmd.kind = ControlKind::kReset;
    } else if (kind == "next-coil") {
      cmd.kind = ControlKind::kNextCoil;
    } else if (kind == "detach") {
      cmd.kind = ControlKind::kDetach;
    } else {
      *error = where + ".kind \"" + kind +
               "\" is unknown (push, pull, stop, target, rotate, tip, pause, resume, reset, next-coil, detach)";
      return false;
    }
    out->push_back(tc);
  }
  std::stable_sort(out->begin(), out->end(),
                   [](const TimedCommand& a, const TimedCommand& b) { return a.time_s < b.time_s; });
  return true;
}

bool LoadGesture(const std::string& path, std::vector<TimedCommand>* out, std::string* error) {
  json j;
  if (!ReadJsonFile(path, "gesture file", &j, error)) return false;
  if (!ParseGesture(j, out, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace coilsim::server
