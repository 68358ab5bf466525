// `coilsim gesture FILE` against a live server: the shipped push-pause-pull
// gesture deploys the coil as its closed form says; a rejected command and a
// missing server give their exit codes.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.h"
#include "server_fixture.h"
#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "test_env.h"

namespace coilsim::test {
namespace {

using std::chrono::milliseconds;
constexpr int kDefaultDomain = 175;
const std::string kGestures = COILSIM_GESTURES_DIR;

// Deployed length (m) of server/gestures/push-pause-pull.json at gesture time
// t (s), as the batch mode plays it: push 10 mm/s from 0; pause 3..4; pull
// 5 mm/s from 4; from 6 a target of 40 mm approached at the last feed speed
// (5 mm/s), reached at t = 10.
double PushPausePullLengthM(double t) {
  if (t <= 3.0) return 0.010 * t;
  if (t <= 4.0) return 0.030;
  if (t <= 6.0) return 0.030 - 0.005 * (t - 4.0);
  return std::min(0.040, 0.020 + 0.005 * (t - 6.0));
}

struct Sample {
  double sim_time_s, deployed_m;
  bool paused;
};

class GestureClientTest : public ServerPerTest {
 protected:
  GestureClientTest() : ServerPerTest(kDefaultDomain) {}
  RunResult Gesture(const std::string& file, std::vector<std::string> extra, milliseconds timeout) {
    std::vector<std::string> argv = {COILSIM_CLI_PATH, "gesture", file, "--domain", domain_, "--session", session_,
                                     "--client-id", "gesture-" + session_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return RunProgram(argv, timeout);
  }
  std::vector<nlohmann::json> JsonLines(const std::string& out) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
    }
    return lines;
  }

};

TEST_F(GestureClientTest, PushPausePullIsAcceptedAndDeploysAsItsClosedForm) {
  StartServer();
  dds::Node node(TestDomain(kDefaultDomain), session_, dds::ParticipantOptions{});
  std::mutex mutex;
  std::vector<Sample> samples;
  dds::Reader<msg::CoilState, msg::CoilStatePubSubType> states(
      &node, dds::kStateTopic, dds::TopicKind::kState, [&](const msg::CoilState& s, const auto&) {
        std::lock_guard<std::mutex> lock(mutex);
        samples.push_back({s.sim_time_s(), s.deployed_length_m(), s.paused()});
      });
  const RunResult run = Gesture(kGestures + "/push-pause-pull.json", {"--json", "--wait-settle", "1.5"},
                                milliseconds(40000));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto lines = JsonLines(run.out);
  ASSERT_EQ(lines.size(), 8u) << run.out;  // 7 answers and the summary
  double start_sim_s = -1.0;
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    EXPECT_TRUE(lines[i]["answer"]["accepted"].get<bool>()) << lines[i].dump();
    if (i == 0) {
      EXPECT_EQ(lines[i]["kind"], "push");
      start_sim_s = lines[i]["answer"]["sim_time_s"].get<double>();
    }
  }
  EXPECT_EQ(lines.back()["summary"]["rejected"], 0);
  EXPECT_GT(lines.back()["summary"]["keep_alive_resends"].get<int>(), 10);  // 10 s of motion, every 0.5 s

  std::vector<Sample> seen;
  {
    std::lock_guard<std::mutex> lock(mutex);
    seen = samples;
  }
  // Simulated time stands still during the live pause (3..4 s of gesture
  // time): gesture time is simulated time since the push, plus 1 s after it.
  double max_error_m = 0.0, worst_t = 0.0;
  size_t compared = 0;
  for (const Sample& s : seen) {
    const double tau = s.sim_time_s - start_sim_s;
    if (tau < 0.0) continue;
    const double t = tau <= 3.0 ? tau : tau + 1.0;
    if (t > 10.5) continue;
    const double error_m = std::abs(s.deployed_m - PushPausePullLengthM(t));
    if (error_m > max_error_m) {
      max_error_m = error_m;
      worst_t = t;
    }
    ++compared;
  }
  std::printf("gesture: %zu states compared, max |deployed - closed form| = %.3f mm (%.2f %% of 40 mm) at t = %.3f s\n",
              compared, 1e3 * max_error_m, 100.0 * max_error_m / 0.040, worst_t);
  EXPECT_GT(compared, 400u);
  // A transition late by d costs v d: 10 ms at 10 mm/s is 0.1 mm (0.25 %);
  // 2 % allows 80 ms of scheduling delay on a loaded machine.
  EXPECT_LT(max_error_m, 0.02 * 0.040);
  ASSERT_FALSE(seen.empty());
  EXPECT_NEAR(seen.back().deployed_m, 0.040, 1e-9) << "the target length is reached exactly";
}

TEST_F(GestureClientTest, RejectedCommandGivesExitCode1) {
  StartServer();
  const std::string file = ScratchPath(session_ + ".gesture.json");
  std::ofstream(file) << R"({"commands": [{"t_s": 0.0, "kind": "push", "speed_mm_per_s": 80},
                                          {"t_s": 0.2, "kind": "stop"}]})";
  const RunResult run = Gesture(file, {}, milliseconds(20000));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("REASON_OUT_OF_RANGE"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1 accepted, 1 rejected"), std::string::npos) << run.out;
  std::remove(file.c_str());
}

TEST_F(GestureClientTest, NoServerGivesExitCode3AndABadFileExitCode2) {
  const RunResult none = Gesture(kGestures + "/push-pause-pull.json", {"--timeout", "1"}, milliseconds(10000));
  EXPECT_EQ(none.exit_code, 3) << none.err;
  EXPECT_NE(none.err.find("no server"), std::string::npos) << none.err;
  const std::string file = ScratchPath(session_ + ".bad.json");
  std::ofstream(file) << R"({"commands": [{"t_s": 0.0, "kind": "push"}]})";
  const RunResult bad = Gesture(file, {}, milliseconds(10000));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("commands[0].speed_mm_per_s must be a number >= 0"), std::string::npos) << bad.err;
  std::remove(file.c_str());
}

}  // namespace
}  // namespace coilsim::test
