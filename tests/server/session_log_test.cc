// Session logs: written line by line, read back (a line cut by a crash is
// ignored, any other damage is an error with its line number), and replayed
// in lockstep.
#include "server/session_log.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace coilsim::server {
namespace {

std::string Scratch(const std::string& tag) {
  return ::testing::TempDir() + "/session_log_" + tag + "_" + std::to_string(getpid()) + ".jsonl";
}

nlohmann::json Header(const nlohmann::json& case_json) {
  return {{"type", "header"}, {"format", "coilsim-session-log"}, {"version", 1}, {"session", "t"},
          {"case_json", case_json}, {"case_base_dir", "."}, {"time_step_s", 1e-3}};
}

nlohmann::json SmallCase() {
  nlohmann::json c = nlohmann::json::parse(DefaultCaseJson());
  c["coils"][0]["elements"] = 40;
  c["coils"][0]["length_mm"] = 20;
  return c;
}

TEST(SessionLog, RoundTripsCommandsAndIgnoresACutLastLine) {
  const std::string path = Scratch("roundtrip");
  {
    SessionLog log;
    std::string error;
    ASSERT_TRUE(log.Open(path, Header(SmallCase()), &error)) << error;
    ControlCommand push{ControlKind::kPushSpeed, 0.0123456789012345678, {}};
    EXPECT_TRUE(log.Append(CommandLine(7, 0.007, "client", "alice", 42, push)));
    ControlCommand tip{ControlKind::kTipPose, 0.0, {}};
    tip.tip.tip_position_m = physics::Vec3(1e-3, -2e-3, 1.0 / 3.0);
    tip.tip.tip_orientation = physics::Quat(Eigen::AngleAxisd(0.3, physics::Vec3::UnitY()));
    EXPECT_TRUE(log.Append(CommandLine(9, 0.009, "client", "alice", 43, tip)));
  }
  {
    std::ofstream out(path, std::ios::app);
    out << R"({"type":"command","step":12,"kind":"pu)";  // the server died while writing
  }
  SessionRecord record;
  std::string error;
  ASSERT_TRUE(LoadSessionLog(path, &record, &error)) << error;
  ASSERT_EQ(record.commands.size(), 2u);
  EXPECT_EQ(record.commands[0].step, 7);
  EXPECT_EQ(record.commands[0].client_id, "alice");
  EXPECT_EQ(record.commands[0].sequence_number, 42u);
  EXPECT_EQ(record.commands[0].command.value_si, 0.0123456789012345678);  // bit for bit
  EXPECT_EQ(record.commands[1].command.kind, ControlKind::kTipPose);
  EXPECT_EQ(record.commands[1].command.tip.tip_position_m.z(), 1.0 / 3.0);
  EXPECT_FALSE(record.has_end);
  std::remove(path.c_str());
}

TEST(SessionLog, DamagedLineIsAnErrorWithItsLineNumber) {
  const std::string path = Scratch("damaged");
  {
    std::ofstream out(path);
    out << Header(SmallCase()).dump() << "\n";
    out << R"({"type":"command","step":1,"kind":"push_speed","value_si":0.01})" << "\n";
    out << R"({"type":"command","step":2,"kind":"warp_speed","value_si":1})" << "\n";
  }
  SessionRecord record;
  std::string error;
  EXPECT_FALSE(LoadSessionLog(path, &record, &error));
  EXPECT_NE(error.find(":3:"), std::string::npos) << error;
  {
    std::ofstream out(path);
    out << R"({"type":"command","step":1,"kind":"push_speed","value_si":0.01})" << "\n";
  }
  EXPECT_FALSE(LoadSessionLog(path, &record, &error));  // no header
  EXPECT_NE(error.find("header"), std::string::npos) << error;
  std::remove(path.c_str());
}

// A push of v from step 0 and an end at step n deploy v n h of coil
// (the feed is exact: the catheter advances v h per step).
TEST(SessionLog, ReplayAppliesCommandsAtTheirSteps) {
  SessionRecord record;
  record.header = Header(SmallCase());
  record.commands.push_back({0, "client", "a", 1, ControlCommand{ControlKind::kPushSpeed, 0.01, {}}});
  record.commands.push_back({300, "server", "a", 0, ControlCommand{ControlKind::kStopMotion, 0.0, {}}});
  record.has_end = false;
  record.commands.push_back({500, "client", "a", 2, ControlCommand{ControlKind::kPause, 0.0, {}}});
  Case c;
  std::string error;
  ASSERT_TRUE(CaseFromLog(record, &c, &error)) << error;
  const nlohmann::json result = RunReplay(c, record);
  ASSERT_EQ(result["status"], "ok");
  EXPECT_EQ(result["steps"], 500);
  EXPECT_NEAR(result["deployed_length_m"].get<double>(), 0.01 * 300 * 1e-3, 1e-12);
  // Replaying against its own end line matches bit for bit.
  record.has_end = true;
  record.end_step = 500;
  for (const auto& x : result["nodes_m"]) record.end_nodes_m.emplace_back(x[0], x[1], x[2]);
  const nlohmann::json again = RunReplay(c, record);
  EXPECT_TRUE(again["matches_live"].get<bool>());
  record.end_nodes_m[3].x() += 1e-15;
  EXPECT_FALSE(RunReplay(c, record)["matches_live"].get<bool>());
  EXPECT_EQ(result["jammed_steps"], 0);
  EXPECT_EQ(result["jammed_at_end_steps"], 0);
}

// A replayed session reports its jams as a batch run does: here every step
// jams (contacts on, in free space, with a negative overlap budget), so all
// 200 of them, and all in a row up to the end.
TEST(SessionLog, ReplayCountsJammedSteps) {
  nlohmann::json case_json = SmallCase();
  case_json["contact"]["enabled"] = true;
  SessionRecord record;
  record.header = Header(case_json);
  record.commands.push_back({0, "client", "a", 1, ControlCommand{ControlKind::kPushSpeed, 0.01, {}}});
  record.commands.push_back({200, "client", "a", 2, ControlCommand{ControlKind::kStopMotion, 0.0, {}}});
  record.has_end = false;
  Case c;
  std::string error;
  ASSERT_TRUE(CaseFromLog(record, &c, &error)) << error;
  ASSERT_TRUE(c.model.contact.enabled);
  c.model.contact.jam_overlap_m = -1.0;  // m: every step jams
  const nlohmann::json result = RunReplay(c, record);
  ASSERT_EQ(result["status"], "ok");
  EXPECT_EQ(result["steps"], 200);
  EXPECT_EQ(result["jammed_steps"], 200);
  EXPECT_EQ(result["jammed_at_end_steps"], 200);
  EXPECT_EQ(result["deployed_length_m"].get<double>(), 0.0);
}

}  // namespace
}  // namespace coilsim::server
