// Tests of the `coilsim` client: argument handling (by running the binary),
// unit conversions (by calling the client library), and `send` / `monitor`
// against a fake server on a loopback domain of their own.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "args.h"
#include "child_process.h"
#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "coilsim/version.h"
#include "command_builder.h"
#include "sample_queue.h"
#include "test_env.h"
#include "test_samples.h"

namespace coilsim::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr int kDefaultDomain = 172;
constexpr milliseconds kRunTimeout{10000};

RunResult Cli(std::vector<std::string> args) {
  args.insert(args.begin(), COILSIM_CLI_PATH);
  return RunProgram(args, kRunTimeout);
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---------------------------------------------------------------- arguments

TEST(CoilsimCli, HelpMentionsEverySubcommand) {
  const RunResult help = Cli({"--help"});
  ASSERT_EQ(help.exit_code, 0) << help.err;
  for (const char* subcommand : {"send", "monitor"}) {
    EXPECT_TRUE(Contains(help.out, subcommand)) << subcommand;
    const RunResult sub_help = Cli({subcommand, "--help"});
    EXPECT_EQ(sub_help.exit_code, 0) << subcommand << ": " << sub_help.err;
    EXPECT_TRUE(Contains(sub_help.out, std::string("coilsim ") + subcommand)) << sub_help.out;
  }
  const RunResult send_help = Cli({"send", "--help"});
  for (const auto& kind : cli::SendKinds()) EXPECT_TRUE(Contains(send_help.out, kind.name)) << kind.name;
}

TEST(CoilsimCli, VersionPrintsTheProjectVersion) {
  const RunResult version = Cli({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_TRUE(Contains(version.out, kVersion)) << version.out;
}

TEST(CoilsimCli, BadArgumentsExitWithCode2AndSayWhy) {
  struct Case {
    std::vector<std::string> args;
    std::string in_message;  // a part of the stderr message
  };
  const std::vector<Case> cases = {
      {{}, "missing SUBCOMMAND"},
      {{"bogus"}, "bogus"},
      {{"--bogus"}, "--bogus"},
      {{"send", "push", "--speed-mm-per-s", "abc"}, "abc"},
      {{"send", "push", "--speed-mm-per-s", "1.5mm"}, "1.5mm"},
      {{"send", "push"}, "--speed-mm-per-s"},
      {{"send"}, "missing KIND"},
      {{"send", "fly"}, "fly"},
      {{"send", "pause", "--length-mm", "3"}, "does not apply"},
      {{"send", "tip", "--position-mm", "1,2", "--direction", "0,0,1"}, "three numbers"},
      {{"send", "tip", "--position-mm", "1,2,3", "--direction", "0,0,0"}, "zero"},
      {{"send", "request-control", "--role", "king"}, "king"},
      {{"send", "stop", "--timeout", "-1"}, "--timeout"},
      {{"send", "stop", "--domain", "233"}, "--domain"},
      {{"send", "stop", "--transport", "udp"}, "--transport"},
      {{"send", "stop", "--session"}, "needs a value"},
      {{"monitor", "--topics", "state,foo"}, "foo"},
      {{"monitor", "extra"}, "extra"},
  };
  for (const auto& c : cases) {
    const RunResult result = Cli(c.args);
    std::string joined;
    for (const auto& arg : c.args) joined += arg + " ";
    EXPECT_EQ(result.exit_code, 2) << "coilsim " << joined << "\n" << result.err;
    EXPECT_TRUE(Contains(result.err, c.in_message)) << "coilsim " << joined << "\n" << result.err;
    EXPECT_EQ(result.out, "") << "coilsim " << joined;
  }
}

// ---------------------------------------------------------------- conversions

// v rotated by the unit quaternion q: v + 2w (u x v) + 2 u x (u x v), u = (x, y, z).
std::array<double, 3> Rotate(const msg::Quat& q, const std::array<double, 3>& v) {
  const std::array<double, 3> u = {q.x(), q.y(), q.z()};
  const auto cross = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const auto uv = cross(u, v);
  const auto uuv = cross(u, uv);
  return {v[0] + 2 * (q.w() * uv[0] + uuv[0]), v[1] + 2 * (q.w() * uv[1] + uuv[1]),
          v[2] + 2 * (q.w() * uv[2] + uuv[2])};
}

TEST(CoilsimCliConversions, TipQuaternionRotatesLocalZOntoTheDirection) {
  const std::vector<std::array<double, 3>> directions = {
      {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 2, 3}, {-0.3, 0.1, -5}, {1e-3, 0, -1}};
  for (const auto& d : directions) {
    const msg::Quat q = cli::QuaternionFromZTo(d);
    const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // A few roundings in each of ~10 operations: 1e-15 is tens of ulps at 1.
    EXPECT_NEAR(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z(), 1.0, 1e-15);
    const auto z_rotated = Rotate(q, {0, 0, 1});
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(z_rotated[i], d[i] / norm, 1e-14) << d[0] << "," << d[1] << "," << d[2];
  }
  EXPECT_THROW(cli::QuaternionFromZTo({0, 0, 0}), cli::UsageError);
}

msg::Command Build(const std::string& kind, const std::vector<std::string>& args) {
  const cli::ParsedArgs parsed = cli::ParseArgs(args, cli::SendKindOptionSpecs());
  return cli::BuildCommand(*cli::FindSendKind(kind), parsed, "s", "c", 7);
}

TEST(CoilsimCliConversions, CommandsAreSentInSiUnits) {
  EXPECT_EQ(Build("push", {"--speed-mm-per-s", "2.5"}).value(), 2.5 * 1e-3);
  EXPECT_EQ(Build("push", {"--speed-mm-per-s", "-2.5"}).value(), -2.5 * 1e-3);
  EXPECT_EQ(Build("pull", {"--speed-mm-per-s", "4"}).value(), -4 * 1e-3);
  EXPECT_EQ(Build("pull", {"--speed-mm-per-s", "4"}).kind(), msg::COMMAND_PUSH_SPEED);
  EXPECT_EQ(Build("stop", {}).value(), 0.0);
  EXPECT_EQ(Build("target", {"--length-mm", "120"}).value(), 120 * 1e-3);
  EXPECT_EQ(Build("target", {"--length-mm", "120"}).kind(), msg::COMMAND_TARGET_LENGTH);
  EXPECT_DOUBLE_EQ(Build("rotate", {"--rate-deg-per-s", "90"}).value(), M_PI / 2);
  EXPECT_EQ(Build("request-control", {"--role", "instructor"}).value(), double(msg::ROLE_INSTRUCTOR));
  EXPECT_EQ(Build("request-control", {"--role", "operator"}).kind(), msg::COMMAND_REQUEST_CONTROL);
  const msg::Command tip = Build("tip", {"--position-mm", "1,-2,30", "--direction", "0,0,2"});
  EXPECT_EQ(tip.kind(), msg::COMMAND_TIP_POSE);
  EXPECT_EQ(tip.tip_pose().position().x(), 1 * 1e-3);
  EXPECT_EQ(tip.tip_pose().position().y(), -2 * 1e-3);
  EXPECT_EQ(tip.tip_pose().position().z(), 30 * 1e-3);
  EXPECT_EQ(tip.tip_pose().orientation().w(), 1.0);
  const msg::Command pause = Build("pause", {});
  EXPECT_EQ(pause.kind(), msg::COMMAND_PAUSE);
  EXPECT_EQ(pause.session(), "s");
  EXPECT_EQ(pause.client_id(), "c");
  EXPECT_EQ(pause.sequence_number(), 7u);
  // Anything strtod reads is passed through: the server judges the range.
  EXPECT_TRUE(std::isnan(Build("push", {"--speed-mm-per-s", "nan"}).value()));
  EXPECT_TRUE(std::isinf(Build("push", {"--speed-mm-per-s", "inf"}).value()));
}

// ---------------------------------------------------------------- against a fake server

// Answers nothing by itself: a test pops the commands and writes the events.
class FakeServer {
 public:
  explicit FakeServer(const std::string& session)
      : node_(TestDomain(kDefaultDomain), session, Participant()),
        commands_(64),
        command_reader_(&node_, dds::kCommandTopic, dds::TopicKind::kCommand,
                        [this](const msg::Command& command, const auto&) { commands_.Push(command); }),
        event_writer_(&node_, dds::kEventTopic, dds::TopicKind::kEvent),
        state_writer_(&node_, dds::kStateTopic, dds::TopicKind::kState),
        scene_writer_(&node_, dds::kSceneTopic, dds::TopicKind::kScene) {}

  std::optional<msg::Command> NextCommand(milliseconds timeout) { return commands_.PopUntil(Clock::now() + timeout); }

  // Answers `command`, once the event writer has matched the client's reader.
  bool Answer(const msg::Command& command, bool accepted) {
    if (!event_writer_.matched().WaitFor(1, milliseconds(5000))) return false;
    msg::Event event;
    event.session(command.session());
    event.client_id(command.client_id());
    event.sequence_number(command.sequence_number());
    event.accepted(accepted);
    event.reason(accepted ? msg::REASON_NONE : msg::REASON_OUT_OF_RANGE);
    event.text(accepted ? "applied" : "speed above the limit");
    event.step(12);
    event.sim_time_s(0.0012);
    return event_writer_.Write(event);
  }
  dds::Writer<msg::CoilState, msg::CoilStatePubSubType>& state_writer() { return state_writer_; }
  dds::Writer<msg::Scene, msg::ScenePubSubType>& scene_writer() { return scene_writer_; }

 private:
  static dds::ParticipantOptions Participant() {
    dds::ParticipantOptions options;
    options.name = "coilsim_cli_test-server";
    options.transport = dds::Transport::kLoopback;
    return options;
  }

  dds::Node node_;
  cli::SampleQueue<msg::Command> commands_;
  dds::Reader<msg::Command, msg::CommandPubSubType> command_reader_;
  dds::Writer<msg::Event, msg::EventPubSubType> event_writer_;
  dds::Writer<msg::CoilState, msg::CoilStatePubSubType> state_writer_;
  dds::Writer<msg::Scene, msg::ScenePubSubType> scene_writer_;
};

std::vector<std::string> On(const std::string& session, std::vector<std::string> args) {
  for (const char* part : {"--domain", "", "--session", "", "--transport", "loopback"}) args.push_back(part);
  args[args.size() - 5] = std::to_string(TestDomain(kDefaultDomain));
  args[args.size() - 3] = session;
  args.insert(args.begin(), COILSIM_CLI_PATH);
  return args;
}

struct SendOutcome {
  std::optional<msg::Command> command;  // as the server received it
  std::optional<int> exit_code;
  std::string out, err;
};

// Runs `coilsim send ...` and answers its command with `accept`.
SendOutcome SendThroughFakeServer(const std::string& session, const std::vector<std::string>& send_args,
                                  bool accept) {
  FakeServer server(session);
  const std::string out_path = ScratchPath(session + ".out");
  const std::string err_path = ScratchPath(session + ".err");
  SendOutcome outcome;
  {
    ChildProcess cli(On(session, send_args), out_path, err_path);
    outcome.command = server.NextCommand(milliseconds(8000));
    if (outcome.command) server.Answer(*outcome.command, accept);
    outcome.exit_code = cli.WaitExit(milliseconds(8000));
  }
  outcome.out = ReadFile(out_path);
  outcome.err = ReadFile(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return outcome;
}

TEST(CoilsimCliSend, AcceptedCommandExitsWith0) {
  const std::string session = TestSession("cli-send-accepted");
  const auto start = std::chrono::system_clock::now().time_since_epoch();
  const SendOutcome outcome = SendThroughFakeServer(
      session, {"send", "push", "--speed-mm-per-s", "2.5", "--client-id", "cli-test", "--timeout", "8", "--as", "none"}, true);
  ASSERT_TRUE(outcome.command) << outcome.err;
  EXPECT_EQ(outcome.command->session(), session);
  EXPECT_EQ(outcome.command->client_id(), "cli-test");
  EXPECT_EQ(outcome.command->kind(), msg::COMMAND_PUSH_SPEED);
  EXPECT_EQ(outcome.command->value(), 2.5 * 1e-3);
  // Microseconds since the epoch, taken after the test started.
  EXPECT_GE(outcome.command->sequence_number(),
            static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(start).count()));
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_TRUE(Contains(outcome.out, "accepted")) << outcome.out;
}

TEST(CoilsimCliSend, RejectedCommandExitsWith1AndPrintsTheReason) {
  const std::string session = TestSession("cli-send-rejected");
  const SendOutcome outcome = SendThroughFakeServer(
      session, {"send", "tip", "--position-mm", "1,2,3", "--direction", "0,1,0", "--json", "--timeout", "8", "--as", "none"}, false);
  ASSERT_TRUE(outcome.command) << outcome.err;
  EXPECT_EQ(outcome.command->kind(), msg::COMMAND_TIP_POSE);
  EXPECT_EQ(outcome.command->tip_pose().position().z(), 3 * 1e-3);
  EXPECT_NEAR(outcome.command->tip_pose().orientation().w(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(outcome.exit_code, 1) << outcome.err;
  const auto json = nlohmann::json::parse(outcome.out);
  EXPECT_EQ(json.at("topic"), "event");
  EXPECT_EQ(json.at("accepted"), false);
  EXPECT_EQ(json.at("reason"), "REASON_OUT_OF_RANGE");
  EXPECT_EQ(json.at("sequence_number"), outcome.command->sequence_number());
}

TEST(CoilsimCliSend, NoServerExitsWith3AfterTheTimeout) {
  const std::string session = TestSession("cli-send-no-server");
  const auto start = Clock::now();
  const RunResult result = RunProgram(On(session, {"send", "pause", "--timeout", "0.5"}), kRunTimeout);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_TRUE(Contains(result.err, "no server")) << result.err;
  EXPECT_GE(elapsed_s, 0.5);
  EXPECT_LT(elapsed_s, 5.0);
}

// ---------------------------------------------------------------- monitor

std::vector<nlohmann::json> JsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(CoilsimCliMonitor, PrintsStatesAndTheSceneAsJsonAndStopsOnSigterm) {
  const std::string session = TestSession("cli-monitor");
  FakeServer server(session);
  ASSERT_TRUE(server.scene_writer().Write(MakeTestScene(session)));  // before the monitor exists
  const std::string out_path = ScratchPath(session + ".out");
  const std::string err_path = ScratchPath(session + ".err");
  ChildProcess monitor(On(session, {"monitor", "--json", "--topics", "state,scene"}), out_path, err_path);
  ASSERT_TRUE(monitor.started()) << monitor.error();

  // Publish states until the monitor has printed a few, then stop it as a user would.
  const auto deadline = Clock::now() + std::chrono::seconds(8);
  uint64_t step = 1;
  while (Clock::now() < deadline && !monitor.WaitExit(milliseconds(0))) {
    server.state_writer().Write(MakeTestState(session, 201, step++));
    std::this_thread::sleep_for(milliseconds(50));
    const std::string out = ReadFile(out_path);
    if (Contains(out, "\"scene\"") && std::count(out.begin(), out.end(), '\n') >= 4) break;
  }
  monitor.Signal(SIGTERM);
  const auto exit_code = monitor.WaitExit(milliseconds(3000));
  const std::string out = ReadFile(out_path);
  const std::string err = ReadFile(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  ASSERT_TRUE(exit_code) << "the monitor did not stop on SIGTERM";
  EXPECT_EQ(*exit_code, 0) << err;

  int states = 0;
  int scenes = 0;
  for (const auto& line : JsonLines(out)) {
    if (line.at("topic") == "state") {
      ++states;
      EXPECT_EQ(line.at("node_count"), 201);
      EXPECT_EQ(line.at("session"), session);
      EXPECT_LT(line.at("step").get<uint64_t>(), step);
    } else if (line.at("topic") == "scene") {
      ++scenes;
      EXPECT_EQ(line.at("triangle_count"), 1000);
      EXPECT_EQ(line.at("vertex_count"), 525);
      EXPECT_EQ(line.at("coil_count"), 2);
    } else {
      ADD_FAILURE() << "unexpected line " << line.dump();
    }
  }
  EXPECT_GE(states, 3) << out;
  EXPECT_EQ(scenes, 1) << out;
}

TEST(CoilsimCliMonitor, StopsAfterTheDuration) {
  const std::string session = TestSession("cli-monitor-duration");
  const auto start = Clock::now();
  const RunResult result = RunProgram(On(session, {"monitor", "--duration", "0.5"}), kRunTimeout);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_GE(elapsed_s, 0.5);
  EXPECT_LT(elapsed_s, 5.0);
}

}  // namespace
}  // namespace coilsim::test
