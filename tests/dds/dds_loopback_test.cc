// Loopback DDS integration tests (Foundation issue): a coil state and a command
// exchanged between two processes, and a scene received by a late joiner.
// Every wait is bounded; the whole file runs in a few seconds when discovery
// works and fails (not hangs) within ~15 s when it does not.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include "child_process.h"
#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "test_env.h"
#include "test_samples.h"

namespace coilsim::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using StateWriter = dds::Writer<msg::CoilState, msg::CoilStatePubSubType>;
using CommandReader = dds::Reader<msg::Command, msg::CommandPubSubType>;
using SceneWriter = dds::Writer<msg::Scene, msg::ScenePubSubType>;
using SceneReader = dds::Reader<msg::Scene, msg::ScenePubSubType>;

constexpr int kDefaultDomain = 171;
constexpr size_t kNodeCount = 201;
constexpr uint64_t kFirstStep = 1'000'000'000'000ULL;  // beyond 32 bits
constexpr milliseconds kStatePeriod{50};

dds::ParticipantOptions LoopbackParticipant(const std::string& name) {
  dds::ParticipantOptions options;
  options.name = name;
  options.transport = dds::Transport::kLoopback;
  return options;
}

// The first sample a reader hands over, waited for with a deadline.
template <typename T>
class FirstSample {
 public:
  void Offer(const T& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (sample_) return;
      sample_ = sample;
    }
    ready_.notify_all();
  }
  std::optional<T> WaitFor(milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_for(lock, timeout, [this] { return sample_.has_value(); });
    return sample_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<T> sample_;
};

long long MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration_cast<milliseconds>(Clock::now() - start).count();
}

TEST(DdsLoopback, StateAndCommandBetweenTwoProcesses) {
  const int domain = TestDomain(kDefaultDomain);
  const std::string session = TestSession("dds-state-command");
  dds::Node node(domain, session, LoopbackParticipant("dds_loopback_test"));
  FirstSample<msg::Command> command;
  CommandReader command_reader(&node, dds::kCommandTopic, dds::TopicKind::kCommand,
                               [&command](const msg::Command& sample, const auto&) { command.Offer(sample); });
  StateWriter state_writer(&node, dds::kStateTopic, dds::TopicKind::kState);

  const auto start = Clock::now();
  ChildProcess peer({COILSIM_DDS_PEER_PATH, "--domain", std::to_string(domain), "--session", session, "--nodes",
                     std::to_string(kNodeCount), "--timeout-s", "10"});
  ASSERT_TRUE(peer.started()) << peer.error();

  // Publish states until the peer's command arrives (or 12 s pass, beyond the peer's own 10 s).
  const auto deadline = start + std::chrono::seconds(12);
  uint64_t step = kFirstStep;
  long long state_matched_ms = -1;
  std::optional<msg::Command> received;
  while (!received && Clock::now() < deadline) {
    if (state_matched_ms < 0 && state_writer.matched().count() > 0) state_matched_ms = MillisecondsSince(start);
    ASSERT_TRUE(state_writer.Write(MakeTestState(session, kNodeCount, step)));
    ++step;
    received = command.WaitFor(kStatePeriod);
    if (!received && peer.WaitExit(milliseconds(0))) break;  // the peer gave up: stop early
  }
  const long long command_ms = MillisecondsSince(start);
  ASSERT_TRUE(received) << "no command from the peer after " << command_ms << " ms (state writer matched "
                        << state_writer.matched().count() << ", command reader matched "
                        << command_reader.matched().count() << ", peer exit "
                        << peer.WaitExit(milliseconds(0)).value_or(-1) << ")";

  // The peer echoes the step it saw; everything else follows from that step.
  const uint64_t echoed_step = received->sequence_number();
  EXPECT_GE(echoed_step, kFirstStep);
  EXPECT_LT(echoed_step, step);
  EXPECT_EQ(received->client_id(), kPeerClientIdStateOk) << "the peer found the state altered (see its stderr)";
  const msg::Command expected = MakeEchoCommand(MakeTestState(session, kNodeCount, echoed_step), true);
  EXPECT_EQ(DiffCommands(expected, *received), "");

  const std::optional<int> peer_exit = peer.WaitExit(milliseconds(4000));
  ASSERT_TRUE(peer_exit) << "the peer did not exit after its command was received";
  EXPECT_EQ(*peer_exit, 0);
  std::cout << "state writer matched after " << state_matched_ms << " ms; command received after " << command_ms
            << " ms; peer exited after " << MillisecondsSince(start) << " ms; " << (step - kFirstStep)
            << " states written\n";
  RecordProperty("command_round_trip_ms", static_cast<int>(command_ms));
}

TEST(DdsLoopback, LateJoiningReaderReceivesTheScene) {
  const int domain = TestDomain(kDefaultDomain);
  const std::string session = TestSession("dds-late-scene");
  const msg::Scene scene = MakeTestScene(session);
  ASSERT_EQ(scene.wall_triangles().size(), 1000u);

  dds::Node server(domain, session, LoopbackParticipant("dds_loopback_test-server"));
  SceneWriter writer(&server, dds::kSceneTopic, dds::TopicKind::kScene);
  ASSERT_TRUE(writer.Write(scene));

  // The reader's participant and the reader itself only exist after the write.
  const auto start = Clock::now();
  dds::Node client(domain, session, LoopbackParticipant("dds_loopback_test-client"));
  FirstSample<msg::Scene> received;
  SceneReader reader(&client, dds::kSceneTopic, dds::TopicKind::kScene,
                     [&received](const msg::Scene& sample, const auto&) { received.Offer(sample); });
  const std::optional<msg::Scene> got = received.WaitFor(milliseconds(8000));
  const long long scene_ms = MillisecondsSince(start);
  ASSERT_TRUE(got) << "the late joiner got no scene within " << scene_ms << " ms (reader matched "
                   << reader.matched().count() << ")";
  EXPECT_EQ(DiffScenes(scene, *got), "");
  std::cout << "late joiner received the scene after " << scene_ms << " ms\n";
}

}  // namespace
}  // namespace coilsim::test
