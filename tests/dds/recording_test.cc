// Record, replay and export against live servers on loopback (domain 177):
// a session recorded with `coilsim record`, its commands replayed against a
// fresh server (which accepts them all and deploys the coil), its state
// played back to a viewer, and exported to VTK.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "test_env.h"

namespace coilsim::test {
namespace {

using std::chrono::milliseconds;
constexpr int kDefaultDomain = 177;
const std::string kCases = COILSIM_CASES_DIR;

std::vector<std::string> On(const std::string& session, std::vector<std::string> args) {
  args.insert(args.begin(), COILSIM_CLI_PATH);
  args.insert(args.end(), {"--domain", std::to_string(TestDomain(kDefaultDomain)), "--session", session});
  return args;
}

std::unique_ptr<ChildProcess> Server(const std::string& session) {
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{COILSIM_SERVER_PATH, "--case", kCases + "/free-helical.json", "--domain",
                               std::to_string(TestDomain(kDefaultDomain)), "--session", session, "--no-session-log"},
      "", ScratchPath(session + ".server.err"));
}

nlohmann::json LastJsonLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '{') last = line;
  }
  return last.empty() ? nlohmann::json() : nlohmann::json::parse(last);
}

int Count(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(Recording, RecordReplayAgainstAFreshServerAndExport) {
  const std::string a = TestSession("rec-a"), b = TestSession("rec-b"), c = TestSession("rec-c");
  const std::string mcap = ScratchPath("session.mcap");
  auto server_a = Server(a);
  // Record session a while a client pushes.
  const std::string rec_out = ScratchPath("record.out");
  ChildProcess recorder(On(a, {"record", "--out", mcap, "--duration", "3.5", "--json"}), rec_out,
                        ScratchPath("record.err"));
  std::this_thread::sleep_for(milliseconds(1000));
  const RunResult push = RunProgram(On(a, {"send", "push", "--speed-mm-per-s", "10", "--hold", "1.2"}),
                                    milliseconds(15000));
  ASSERT_EQ(push.exit_code, 0) << push.err;
  ASSERT_EQ(recorder.WaitExit(milliseconds(15000)), 0);
  const nlohmann::json recorded = LastJsonLine(ReadFile(rec_out));
  ASSERT_TRUE(recorded.is_object()) << ReadFile(rec_out);
  const int commands = recorded["channels"]["coilsim/command"].get<int>();
  const int states = recorded["channels"]["coilsim/state"].get<int>();
  EXPECT_GE(commands, 3);  // request control, push, resends
  EXPECT_GT(states, 60);
  EXPECT_EQ(recorded["channels"]["coilsim/scene"].get<int>(), 1);  // the late joiner got the scene
  server_a->Signal(SIGTERM);
  server_a->WaitExit(milliseconds(5000));

  // Replay the commands against a fresh server, twice as fast.
  auto server_b = Server(b);
  const RunResult replay = RunProgram(On(b, {"replay", mcap, "--speed", "2", "--json"}), milliseconds(30000));
  ASSERT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  const nlohmann::json replayed = LastJsonLine(replay.out);
  EXPECT_EQ(replayed["published"].get<int>(), commands);
  EXPECT_EQ(replayed["accepted"].get<int>(), commands);
  EXPECT_EQ(replayed["rejected"].get<int>(), 0);
  const RunResult state = RunProgram(On(b, {"monitor", "--json", "--topics", "state", "--duration", "1"}),
                                     milliseconds(15000));
  const nlohmann::json last_state = LastJsonLine(state.out);
  ASSERT_TRUE(last_state.is_object()) << state.out << state.err;
  // The coil moved (how far depends on how fast the server ran on a loaded machine:
  // the replay is paced by the wall clock, the server by its real-time factor).
  EXPECT_GT(last_state["deployed_length_m"].get<double>(), 1e-4) << last_state.dump();
  server_b->Signal(SIGTERM);
  server_b->WaitExit(milliseconds(5000));

  // Play the recorded state back to a viewer (no server on session c).
  const std::string viewer_out = ScratchPath("viewer.out");
  ChildProcess viewer(On(c, {"monitor", "--json", "--topics", "state,scene", "--duration", "6"}), viewer_out, "");
  const RunResult playback = RunProgram(On(c, {"replay", mcap, "--what", "state", "--speed", "4", "--json"}),
                                        milliseconds(30000));
  ASSERT_EQ(playback.exit_code, 0) << playback.err;
  viewer.WaitExit(milliseconds(10000));
  const std::string seen = ReadFile(viewer_out);
  EXPECT_GT(Count(seen, "\"topic\":\"state\""), states / 2) << seen.substr(0, 300);
  EXPECT_EQ(Count(seen, "\"topic\":\"scene\""), 1);

  // Export to VTK: one .vtp per state frame, the .pvd series.
  const std::string dir = ScratchPath("vtk");
  const RunResult exported = RunProgram({COILSIM_CLI_PATH, "export", mcap, "--out", dir, "--json"}, milliseconds(30000));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(LastJsonLine(exported.out)["frames"].get<int>(), states);
  const std::string pvd = ReadFile(dir + "/coil.pvd");
  EXPECT_EQ(Count(pvd, "<DataSet "), states);
  const std::string first = ReadFile(dir + "/coil_000000.vtp");
  EXPECT_NE(first.find("NumberOfPoints=\"201\""), std::string::npos);
}

TEST(Recording, ReplayOfAMissingOrDamagedFileSaysWhy) {
  const RunResult missing = RunProgram({COILSIM_CLI_PATH, "replay", "/nonexistent.mcap"}, milliseconds(10000));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos) << missing.err;
  const std::string junk = ScratchPath("junk.mcap");
  std::ofstream(junk) << "this is not an mcap file, just some text long enough to be read";
  const RunResult bad = RunProgram({COILSIM_CLI_PATH, "export", junk, "--out", ScratchPath("junk-vtk")},
                                   milliseconds(10000));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("not an MCAP"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace coilsim::test
