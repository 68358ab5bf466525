// The client's gesture reader (client_cli/gesture_file.h) against the
// server's (server/gesture.h): every shipped gesture, the documented example
// and malformed ones are read identically (kinds, times, SI values, errors).
// The only test that links both the client and the server library.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gesture_file.h"
#include "server/gesture.h"

namespace coilsim::test {
namespace {

using nlohmann::json;

msg::CommandKind Expected(server::ControlKind kind) {
  switch (kind) {
    case server::ControlKind::kPushSpeed: return msg::COMMAND_PUSH_SPEED;
    case server::ControlKind::kTargetLength: return msg::COMMAND_TARGET_LENGTH;
    case server::ControlKind::kRotationRate: return msg::COMMAND_ROTATION_RATE;
    case server::ControlKind::kTipPose: return msg::COMMAND_TIP_POSE;
    case server::ControlKind::kPause: return msg::COMMAND_PAUSE;
    case server::ControlKind::kResume: return msg::COMMAND_RESUME;
    case server::ControlKind::kReset: return msg::COMMAND_RESET;
    case server::ControlKind::kNextCoil: return msg::COMMAND_NEXT_COIL;
    case server::ControlKind::kDetach: return msg::COMMAND_DETACH;
    case server::ControlKind::kStopMotion: break;  // never in a gesture
  }
  return static_cast<msg::CommandKind>(-1);
}

void ExpectSame(const json& gesture, const std::string& what) {
  std::vector<server::TimedCommand> theirs;
  std::vector<cli::GestureCommand> ours;
  std::string their_error, our_error;
  const bool their_ok = server::ParseGesture(gesture, &theirs, &their_error);
  const bool our_ok = cli::ParseGestureJson(gesture, &ours, &our_error);
  ASSERT_EQ(our_ok, their_ok) << what << ": server says '" << their_error << "', client says '" << our_error << "'";
  if (!their_ok) {
    EXPECT_EQ(our_error, their_error) << what;
    return;
  }
  ASSERT_EQ(ours.size(), theirs.size()) << what;
  for (size_t i = 0; i < ours.size(); ++i) {
    const auto& s = theirs[i];
    const auto& c = ours[i];
    EXPECT_EQ(c.time_s, s.time_s) << what << " #" << i;
    EXPECT_EQ(c.command_kind, Expected(s.command.kind)) << what << " #" << i << " " << c.kind;
    if (s.command.kind == server::ControlKind::kTipPose) {
      const auto& p = c.tip_pose.position();
      EXPECT_EQ(p.x(), s.command.tip.tip_position_m.x()) << what << " #" << i;
      EXPECT_EQ(p.y(), s.command.tip.tip_position_m.y()) << what << " #" << i;
      EXPECT_EQ(p.z(), s.command.tip.tip_position_m.z()) << what << " #" << i;
      // The same rotation (two formulas, so equal to round-off; q and -q alike).
      const auto& q = c.tip_pose.orientation();
      const auto& r = s.command.tip.tip_orientation;
      const double dot = q.w() * r.w() + q.x() * r.x() + q.y() * r.y() + q.z() * r.z();
      EXPECT_NEAR(std::abs(dot), 1.0, 1e-12) << what << " #" << i;
    } else {
      EXPECT_EQ(c.value_si, s.command.value_si) << what << " #" << i << " " << c.kind;
    }
  }
}

TEST(GestureParserCrossCheck, EveryShippedGestureIsReadIdentically) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(COILSIM_GESTURES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    std::vector<server::TimedCommand> theirs;
    std::vector<cli::GestureCommand> ours;
    std::string their_error, our_error;
    ASSERT_TRUE(server::LoadGesture(entry.path().string(), &theirs, &their_error)) << their_error;
    ASSERT_TRUE(cli::LoadGestureFile(entry.path().string(), &ours, &our_error)) << our_error;
    ExpectSame(json::parse(std::ifstream(entry.path())), entry.path().filename().string());
    ++files;
  }
  EXPECT_GE(files, 1);
}

TEST(GestureParserCrossCheck, EveryKindOfTheDocumentedFormat) {
  // docs/case-format.md's example, out of order, with every kind and a tip
  // straight up, sideways and straight down (the special cases of the quaternion).
  ExpectSame(json::parse(R"({"commands": [
    {"t_s": 12.5, "kind": "next-coil"},
    {"t_s": 0.0, "kind": "push", "speed_mm_per_s": 10},
    {"t_s": 3.0, "kind": "pause"},
    {"t_s": 4.0, "kind": "resume"},
    {"t_s": 4.0, "kind": "pull", "speed_mm_per_s": 5},
    {"t_s": 6.0, "kind": "rotate", "rate_deg_per_s": 45},
    {"t_s": 6.0, "kind": "target", "length_mm": 40},
    {"t_s": 7.0, "kind": "rotate", "rate_deg_per_s": -33.3},
    {"t_s": 8.0, "kind": "stop"},
    {"t_s": 9.0, "kind": "tip", "position_mm": [0, 0, 1], "direction": [0, 0.1, 1]},
    {"t_s": 9.5, "kind": "tip", "position_mm": [1.5, -2, 0.25], "direction": [1, 0, 0]},
    {"t_s": 9.7, "kind": "tip", "position_mm": [0, 0, 0], "direction": [0, 0, 3]},
    {"t_s": 12.0, "kind": "detach"},
    {"t_s": 13.0, "kind": "reset"}
  ]})"), "all kinds");
}

TEST(GestureParserCrossCheck, MalformedGesturesAreRejectedWithTheSameMessage) {
  const char* bad[] = {
      R"([])",
      R"({"commands": 3})",
      R"({"commands": [{"kind": "push", "speed_mm_per_s": 1}]})",
      R"({"commands": [{"t_s": -1, "kind": "stop"}]})",
      R"({"commands": [{"t_s": 0, "kind": 7}]})",
      R"({"commands": [{"t_s": 0, "kind": "push"}]})",
      R"({"commands": [{"t_s": 0, "kind": "pull", "speed_mm_per_s": -2}]})",
      R"({"commands": [{"t_s": 0, "kind": "target", "length_mm": "40"}]})",
      R"({"commands": [{"t_s": 0, "kind": "rotate"}]})",
      R"({"commands": [{"t_s": 0, "kind": "tip", "position_mm": [0, 0], "direction": [0, 0, 1]}]})",
      R"({"commands": [{"t_s": 0, "kind": "tip", "position_mm": [0, 0, 0], "direction": [0, 0, 0]}]})",
      R"({"commands": [{"t_s": 0, "kind": "fly"}]})",
      R"({"commands": [{"t_s": 0, "kind": "stop"}, "stop"]})",
  };
  for (const char* text : bad) ExpectSame(json::parse(text), text);
}

}  // namespace
}  // namespace coilsim::test
