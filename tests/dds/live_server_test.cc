// Integration tests of the live server: a real coilsim-server process per
// test (its own session on this executable's loopback domain), driven by
// publishers and subscribers in the test process.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "test_env.h"

namespace coilsim::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr int kDefaultDomain = 173;
const std::string kCases = COILSIM_CASES_DIR;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct StateSample {
  double sim_time_s, deployed_m;
  uint64_t step;
  double tip_x_m;
  bool finite;
  Clock::time_point received;
};

// A client in the test process: commands out, events and state in.
class TestClient {
 public:
  TestClient(const std::string& session, const std::string& client_id)
      : node_(TestDomain(kDefaultDomain), session, dds::ParticipantOptions{}),
        session_(session),
        client_id_(client_id),
        writer_(&node_, dds::kCommandTopic, dds::TopicKind::kCommand),
        events_(&node_, dds::kEventTopic, dds::TopicKind::kEvent,
                [this](const msg::Event& e, const auto&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  event_log_.push_back(e);
                }),
        states_(&node_, dds::kStateTopic, dds::TopicKind::kState, [this](const msg::CoilState& s, const auto&) {
          bool finite = std::isfinite(s.deployed_length_m());
          for (const auto& p : s.node_positions()) finite = finite && std::isfinite(p.x() + p.y() + p.z());
          std::lock_guard<std::mutex> lock(mutex_);
          state_log_.push_back({s.sim_time_s(), s.deployed_length_m(), s.step(), s.catheter_tip().position().x(),
                                finite, Clock::now()});
        }) {}

  bool WaitServer(milliseconds timeout = milliseconds(8000)) {
    return writer_.matched().WaitFor(1, timeout) && events_.matched().WaitFor(1, timeout) &&
           states_.matched().WaitFor(1, timeout) && WaitState(timeout);
  }
  bool WaitState(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (Latest()) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return false;
  }

  msg::Command Make(msg::CommandKind kind, double value = 0.0) {
    msg::Command c;
    c.session(session_);
    c.client_id(client_id_);
    c.sequence_number(++sequence_);
    c.kind(kind);
    c.value(value);
    c.tip_pose().orientation().w(1.0);
    return c;
  }

  // Sends and waits for the answer to that command.
  std::optional<msg::Event> Send(const msg::Command& c, milliseconds timeout = milliseconds(3000)) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      event_seen_ = event_log_.size();  // the answer comes after the command
    }
    writer_.Write(c);
    return WaitEvent(
        [&](const msg::Event& e) { return e.client_id() == c.client_id() && e.sequence_number() == c.sequence_number(); },
        timeout);
  }
  std::optional<msg::Event> Send(msg::CommandKind kind, double value = 0.0) { return Send(Make(kind, value)); }

  // The first event since the last Send (or since the start) that satisfies `pred`.
  template <typename Pred>
  std::optional<msg::Event> WaitEvent(Pred pred, milliseconds timeout) {
    size_t from = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      from = event_seen_;
    }
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (size_t i = from; i < event_log_.size(); ++i) {
          if (pred(event_log_[i])) return event_log_[i];
        }
      }
      std::this_thread::sleep_for(milliseconds(2));
    }
    return std::nullopt;
  }

  std::optional<StateSample> Latest() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_log_.empty()) return std::nullopt;
    return state_log_.back();
  }
  std::vector<StateSample> StatesSince(double sim_time_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<StateSample> out;
    for (const auto& s : state_log_) {
      if (s.sim_time_s >= sim_time_s) out.push_back(s);
    }
    return out;
  }

  const std::string& id() const { return client_id_; }

 private:
  dds::Node node_;
  std::string session_, client_id_;
  uint64_t sequence_ = 0;
  std::mutex mutex_;
  std::vector<msg::Event> event_log_;
  size_t event_seen_ = 0;
  std::vector<StateSample> state_log_;
  dds::Writer<msg::Command, msg::CommandPubSubType> writer_;
  dds::Reader<msg::Event, msg::EventPubSubType> events_;
  dds::Reader<msg::CoilState, msg::CoilStatePubSubType> states_;
};

class LiveServerTest : public ::testing::Test {
 protected:
  void StartServer(const std::string& case_name, std::vector<std::string> extra = {}) {
    session_ = TestSession(::testing::UnitTest::GetInstance()->current_test_info()->name());
    log_path_ = ScratchPath(session_ + ".jsonl");
    std::vector<std::string> argv = {COILSIM_SERVER_PATH, "--case", kCases + "/" + case_name + ".json",
                                     "--domain", std::to_string(TestDomain(kDefaultDomain)), "--session", session_,
                                     "--session-log", log_path_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    server_ = std::make_unique<ChildProcess>(argv, "", ScratchPath(session_ + ".err"));
    ASSERT_TRUE(server_->started()) << server_->error();
  }
  // SIGTERM, and the exit code of a clean shutdown.
  std::optional<int> StopServer() {
    server_->Signal(SIGTERM);
    return server_->WaitExit(milliseconds(10000));
  }
  void TearDown() override {
    if (server_) {
      server_->Signal(SIGTERM);
      server_->WaitExit(milliseconds(5000));
    }
  }
  // Keeps a push alive (the server's silence deadman needs a command every 2 s).
  static void Hold(TestClient* client, msg::CommandKind kind, double value, double seconds) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    while (Clock::now() < end) {
      std::this_thread::sleep_for(milliseconds(400));
      client->Send(kind, value);
    }
  }

  std::string session_, log_path_;
  std::unique_ptr<ChildProcess> server_;
};

// Slope of deployed length against simulated time, least squares.
double Slope(const std::vector<StateSample>& s) {
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (const auto& x : s) {
    st += x.sim_time_s;
    sl += x.deployed_m;
    stt += x.sim_time_s * x.sim_time_s;
    stl += x.sim_time_s * x.deployed_m;
  }
  const double n = static_cast<double>(s.size());
  return (n * stl - st * sl) / (n * stt - st * st);
}

TEST_F(LiveServerTest, PushPullAndTipPoseMoveTheCoil) {
  StartServer("free-helical");
  TestClient client(session_, "operator");
  ASSERT_TRUE(client.WaitServer());
  ASSERT_TRUE(client.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  const auto push = client.Send(msg::COMMAND_PUSH_SPEED, 0.01);
  ASSERT_TRUE(push && push->accepted()) << (push ? push->text() : "no answer");
  Hold(&client, msg::COMMAND_PUSH_SPEED, 0.01, 1.2);
  // States strictly after the acceptance and before the last resend.
  std::vector<StateSample> pushing = client.StatesSince(push->sim_time_s() + 0.01);
  ASSERT_GE(pushing.size(), 20u);
  const double push_slope = Slope(pushing);
  EXPECT_NEAR(push_slope, 0.01, 0.05 * 0.01) << "deployed length rate, m/s";

  const auto pull = client.Send(msg::COMMAND_PUSH_SPEED, -0.01);
  ASSERT_TRUE(pull && pull->accepted());
  Hold(&client, msg::COMMAND_PUSH_SPEED, -0.01, 0.6);
  const auto stop = client.Send(msg::COMMAND_PUSH_SPEED, 0.0);
  ASSERT_TRUE(stop && stop->accepted());
  std::vector<StateSample> pulling;
  for (const auto& s : client.StatesSince(pull->sim_time_s() + 0.01)) {
    if (s.sim_time_s < stop->sim_time_s()) pulling.push_back(s);
  }
  ASSERT_GE(pulling.size(), 10u);
  EXPECT_NEAR(Slope(pulling), -0.01, 0.05 * 0.01);

  msg::Command tip = client.Make(msg::COMMAND_TIP_POSE);
  tip.tip_pose().position().x(0.002);  // 2 mm sideways, reached in 0.1 s at 20 mm/s
  const auto moved = client.Send(tip);
  ASSERT_TRUE(moved && moved->accepted()) << (moved ? moved->text() : "no answer");
  std::this_thread::sleep_for(milliseconds(600));
  const auto latest = client.Latest();
  ASSERT_TRUE(latest);
  EXPECT_NEAR(latest->tip_x_m, 0.002, 1e-9);
  EXPECT_TRUE(latest->finite);
  EXPECT_EQ(StopServer(), 0);
}

TEST_F(LiveServerTest, EachBadCommandIsRejectedWithItsReasonAndTheSimulationGoesOn) {
  StartServer("free-helical");
  TestClient client(session_, "operator");
  TestClient other(session_, "bystander");
  ASSERT_TRUE(client.WaitServer());
  ASSERT_TRUE(other.WaitServer());
  ASSERT_TRUE(client.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    const char* what;
    msg::Command command;
    msg::EventReason reason;
  };
  std::vector<Bad> bad;
  bad.push_back({"NaN speed", client.Make(msg::COMMAND_PUSH_SPEED, nan), msg::REASON_NON_FINITE});
  bad.push_back({"infinite speed", client.Make(msg::COMMAND_PUSH_SPEED, inf), msg::REASON_NON_FINITE});
  bad.push_back({"too fast", client.Make(msg::COMMAND_PUSH_SPEED, 0.2), msg::REASON_OUT_OF_RANGE});
  msg::Command far = client.Make(msg::COMMAND_TIP_POSE);
  far.tip_pose().position().z(1.0);  // 1 m from the scene
  bad.push_back({"tip far outside", far, msg::REASON_OUT_OF_RANGE});
  msg::Command nan_tip = client.Make(msg::COMMAND_TIP_POSE);
  nan_tip.tip_pose().orientation().y(nan);
  bad.push_back({"NaN tip orientation", nan_tip, msg::REASON_NON_FINITE});
  msg::Command unknown = client.Make(msg::COMMAND_PAUSE);
  unknown.kind(static_cast<msg::CommandKind>(42));
  bad.push_back({"unknown kind", unknown, msg::REASON_UNKNOWN_KIND});
  bad.push_back({"no control", other.Make(msg::COMMAND_PUSH_SPEED, 0.01), msg::REASON_NOT_IN_CONTROL});
  for (const auto& b : bad) {
    const auto answer = (b.command.client_id() == other.id() ? other : client).Send(b.command);
    ASSERT_TRUE(answer) << b.what << ": no answer";
    EXPECT_FALSE(answer->accepted()) << b.what;
    EXPECT_EQ(answer->reason(), b.reason) << b.what << ": " << answer->text();
    EXPECT_FALSE(answer->text().empty()) << b.what;
  }
  // A stale sequence number: the same command again.
  const msg::Command ok = client.Make(msg::COMMAND_PUSH_SPEED, 0.01);
  ASSERT_TRUE(client.Send(ok)->accepted());
  const auto stale = client.Send(ok);
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->reason(), msg::REASON_STALE_SEQUENCE) << stale->text();
  // Unharmed: the push accepted above deploys the coil, every state is finite.
  Hold(&client, msg::COMMAND_PUSH_SPEED, 0.01, 0.8);
  const auto states = client.StatesSince(0.0);
  ASSERT_FALSE(states.empty());
  for (const auto& s : states) ASSERT_TRUE(s.finite);
  EXPECT_GT(states.back().deployed_m, 1e-3);  // 8 mm in real time; less when a loaded machine slows the server
  EXPECT_EQ(StopServer(), 0);
}

TEST_F(LiveServerTest, LateSubscriberReceivesTheScene) {
  StartServer("sphere-3d");
  {
    TestClient early(session_, "early");
    ASSERT_TRUE(early.WaitServer());  // the server runs and has published its scene
  }
  std::this_thread::sleep_for(milliseconds(500));
  dds::Node node(TestDomain(kDefaultDomain), session_, dds::ParticipantOptions{});
  std::mutex mutex;
  std::optional<msg::Scene> scene;
  dds::Reader<msg::Scene, msg::ScenePubSubType> reader(&node, dds::kSceneTopic, dds::TopicKind::kScene,
                                                       [&](const msg::Scene& s, const auto&) {
                                                         std::lock_guard<std::mutex> lock(mutex);
                                                         scene = s;
                                                       });
  const auto deadline = Clock::now() + milliseconds(5000);
  while (Clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (scene) break;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(scene) << "no scene within 5 s";
  EXPECT_EQ(scene->session(), session_);
  EXPECT_GE(scene->wall_triangles().size(), 1000u);  // the icosphere sac
  EXPECT_EQ(scene->wall_vertices().size() * 2, scene->wall_triangles().size() + 4);  // Euler: closed sphere
  ASSERT_EQ(scene->coils().size(), 1u);
  EXPECT_EQ(scene->coils()[0].shape(), msg::COIL_SHAPE_THREE_D);
  EXPECT_NEAR(scene->coils()[0].length_m(), 0.1, 1e-12);
  EXPECT_GT(scene->neck_normal().z() * scene->neck_normal().z() + scene->neck_normal().x() * scene->neck_normal().x() +
                scene->neck_normal().y() * scene->neck_normal().y(),
            0.99);
}

TEST_F(LiveServerTest, KillingTheControllingClientStopsThePush) {
  StartServer("free-helical");
  TestClient watcher(session_, "watcher");
  ASSERT_TRUE(watcher.WaitServer());
  ChildProcess pusher({COILSIM_CLI_PATH, "send", "push", "--speed-mm-per-s", "10", "--hold", "60", "--client-id",
                       "victim", "--domain", std::to_string(TestDomain(kDefaultDomain)), "--session", session_},
                      ScratchPath(session_ + ".pusher.out"), ScratchPath(session_ + ".pusher.err"));
  ASSERT_TRUE(pusher.started());
  // Wait until the coil moves.
  const auto deadline = Clock::now() + milliseconds(8000);
  while (Clock::now() < deadline && (!watcher.Latest() || watcher.Latest()->deployed_m < 0.003)) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_GE(watcher.Latest()->deployed_m, 0.003) << "the push did not start";
  const Clock::time_point killed = Clock::now();
  pusher.Signal(SIGKILL);
  const auto deadman = watcher.WaitEvent(
      [](const msg::Event& e) { return e.reason() == msg::REASON_DEADMAN && e.client_id() == "victim"; },
      milliseconds(5000));
  ASSERT_TRUE(deadman) << "no deadman event";
  const double latency_s = Seconds(Clock::now() - killed);
  std::printf("deadman: push stopped %.3f s after SIGKILL (liveliness lease 0.4 s); %s\n", latency_s,
              deadman->text().c_str());
  EXPECT_LT(latency_s, 1.0);
  // The coil stays where it stopped.
  std::this_thread::sleep_for(milliseconds(100));
  const double stopped_m = watcher.Latest()->deployed_m;
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(watcher.Latest()->deployed_m, stopped_m);
}

TEST_F(LiveServerTest, SilentControllerIsStoppedAfterTheTimeout) {
  StartServer("free-helical", {"--silence-timeout-s", "0.5"});
  TestClient client(session_, "sleepy");
  ASSERT_TRUE(client.WaitServer());
  ASSERT_TRUE(client.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  const Clock::time_point sent = Clock::now();
  ASSERT_TRUE(client.Send(msg::COMMAND_PUSH_SPEED, 0.01)->accepted());
  const auto deadman = client.WaitEvent([](const msg::Event& e) { return e.reason() == msg::REASON_DEADMAN; },
                                        milliseconds(5000));
  ASSERT_TRUE(deadman);
  const double after_s = Seconds(Clock::now() - sent);
  EXPECT_GT(after_s, 0.45);
  EXPECT_LT(after_s, 2.0);
  EXPECT_NE(deadman->text().find("sent nothing"), std::string::npos) << deadman->text();
  // Still in control: the next command goes through.
  EXPECT_TRUE(client.Send(msg::COMMAND_PUSH_SPEED, 0.0)->accepted());
}

TEST_F(LiveServerTest, InstructorTakesControlAndTheOperatorIsTold) {
  StartServer("free-helical");
  TestClient op(session_, "trainee");
  TestClient teacher(session_, "teacher");
  ASSERT_TRUE(op.WaitServer());
  ASSERT_TRUE(teacher.WaitServer());
  ASSERT_TRUE(op.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  ASSERT_TRUE(op.Send(msg::COMMAND_PUSH_SPEED, 0.01)->accepted());
  const auto take = teacher.Send(msg::COMMAND_REQUEST_CONTROL, 2);
  ASSERT_TRUE(take && take->accepted());
  const auto told = op.WaitEvent(
      [](const msg::Event& e) { return e.client_id() == "trainee" && e.sequence_number() == 0; }, milliseconds(3000));
  ASSERT_TRUE(told);
  EXPECT_NE(told->text().find("teacher"), std::string::npos) << told->text();
  EXPECT_EQ(op.Send(msg::COMMAND_PUSH_SPEED, 0.01)->reason(), msg::REASON_NOT_IN_CONTROL);
  EXPECT_TRUE(teacher.Send(msg::COMMAND_PAUSE)->accepted());
}

// The metrics topic carries the clinical metrics of the live coil: after a
// push of L into the closed sphere (every deployed millimetre is inside the
// sac), the packing density is pi (d/2)^2 L / V_sac.
TEST_F(LiveServerTest, MetricsTopicCarriesThePackingDensityOfTheLiveCoil) {
  StartServer("sphere-3d");
  TestClient client(session_, "operator");
  ASSERT_TRUE(client.WaitServer());
  dds::Node node(TestDomain(kDefaultDomain), session_, dds::ParticipantOptions{});
  std::mutex mutex;
  std::vector<msg::Metrics> metrics;
  dds::Reader<msg::Metrics, msg::MetricsPubSubType> reader(&node, dds::kMetricsTopic, dds::TopicKind::kMetrics,
                                                           [&](const msg::Metrics& m, const auto&) {
                                                             std::lock_guard<std::mutex> lock(mutex);
                                                             metrics.push_back(m);
                                                           });
  ASSERT_TRUE(reader.matched().WaitFor(1, milliseconds(5000)));
  ASSERT_TRUE(client.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  ASSERT_TRUE(client.Send(msg::COMMAND_TARGET_LENGTH, 0.003)->accepted());  // 3 mm, then the feed stops
  const auto deadline = Clock::now() + milliseconds(20000);
  while (Clock::now() < deadline && (!client.Latest() || client.Latest()->deployed_m < 0.003 - 1e-9)) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_NEAR(client.Latest()->deployed_m, 0.003, 1e-9);
  const double stopped_at_s = client.Latest()->sim_time_s;
  // Metrics computed on a snapshot taken after the feed stopped.
  std::optional<msg::Metrics> settled;
  while (Clock::now() < deadline && !settled) {
    std::this_thread::sleep_for(milliseconds(50));
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& m : metrics) {
      if (m.sim_time_s() > stopped_at_s + 1.0 && std::isfinite(m.packing_density())) settled = m;
    }
  }
  ASSERT_TRUE(settled) << "no finite metrics after the feed stopped";
  const double r_m = 3e-3, d_m = 0.254e-3;
  // The icosphere (s = 4) is inscribed: its volume is 0.22 % below the sphere's.
  const double v_sac = 4.0 / 3.0 * M_PI * r_m * r_m * r_m * (1.0 - 0.0022);
  const double expected = M_PI * 0.25 * d_m * d_m * 0.003 / v_sac;
  EXPECT_NEAR(settled->packing_density(), expected, 0.01 * expected);
  EXPECT_GE(settled->cesr(), 0.0);
  EXPECT_LE(settled->cesr(), 1.0);
  EXPECT_TRUE(std::isnan(settled->neck_coverage()));  // a closed sac has no neck area
}

// The session log of a live run, replayed in lockstep, reproduces the final
// node positions bit for bit.
TEST_F(LiveServerTest, SessionLogReplaysToTheSameFinalNodes) {
  StartServer("free-helical");
  TestClient client(session_, "operator");
  ASSERT_TRUE(client.WaitServer());
  ASSERT_TRUE(client.Send(msg::COMMAND_REQUEST_CONTROL, 1)->accepted());
  ASSERT_TRUE(client.Send(msg::COMMAND_PUSH_SPEED, 0.02)->accepted());
  Hold(&client, msg::COMMAND_PUSH_SPEED, 0.02, 0.8);
  ASSERT_TRUE(client.Send(msg::COMMAND_ROTATION_RATE, 1.0)->accepted());
  msg::Command tip = client.Make(msg::COMMAND_TIP_POSE);
  tip.tip_pose().position().y(0.001);
  ASSERT_TRUE(client.Send(tip)->accepted());
  ASSERT_TRUE(client.Send(msg::COMMAND_PAUSE)->accepted());
  std::this_thread::sleep_for(milliseconds(200));
  ASSERT_TRUE(client.Send(msg::COMMAND_RESUME)->accepted());
  Hold(&client, msg::COMMAND_PUSH_SPEED, -0.01, 0.5);
  ASSERT_EQ(StopServer(), 0);
  const std::string result_path = ScratchPath(session_ + ".replay.json");
  const RunResult replay = RunProgram({COILSIM_SERVER_PATH, "--replay", log_path_, "--result", result_path},
                                      milliseconds(60000));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const auto result = nlohmann::json::parse(ReadFile(result_path));
  EXPECT_TRUE(result["matches_live"].get<bool>());
  EXPECT_EQ(result["max_node_difference_m"].get<double>(), 0.0);
  EXPECT_GT(result["commands_applied"].get<int>(), 5);
  EXPECT_GT(result["deployed_length_m"].get<double>(), 0.01);
}

}  // namespace
}  // namespace coilsim::test
