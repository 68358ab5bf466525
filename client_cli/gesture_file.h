#pragma once
// Gesture files (docs/case-format.md, "Gesture") read by the client: a timed
// list of operator commands, each turned into the msg::Command (SI units) a
// live server receives. The client must not link the server, so this is its
// own reader of the format; tests/dds/gesture_parser_crosscheck_test.cc checks
// that it reads every shipped gesture exactly as server::ParseGesture does.
// Pure functions: no DDS entity, no clock.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "coilsim/msg/command.h"

namespace coilsim::cli {

struct GestureCommand {
  double time_s = 0.0;   // s, gesture time at which the command applies (t_s)
  std::string kind;      // as written in the file: "push", "pull", "stop", "target", ...
  msg::CommandKind command_kind = msg::COMMAND_PAUSE;
  double value_si = 0.0;  // m/s, m or rad/s (by command_kind); 0 for kinds without a value
  msg::Pose tip_pose;     // m / 1, for "tip": position in W, local z onto the direction
};

// Reads `json` into `out`, sorted by time (commands with equal times keep their
// order). False with a message naming the offending entry (e.g.
// "commands[2].speed_mm_per_s must be a number >= 0") on a malformed gesture.
// Speeds are not clamped here: the server rejects a speed above its maximum.
bool ParseGestureJson(const nlohmann::json& json, std::vector<GestureCommand>* out, std::string* error);
bool LoadGestureFile(const std::string& path, std::vector<GestureCommand>* out, std::string* error);

}  // namespace coilsim::cli
