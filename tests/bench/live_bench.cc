// coilsim_live_bench: measures the live server as a user would see it.
//   1. Loop rate with 0 and with 10 state subscribers (separate participants):
//      the server's own metrics (real-time factor, step median, overruns)
//      over a window, and the state rate each subscriber receives.
//   2. Command-to-state latency: a push (or pull) command written while the
//      coil rests, until the first state sample whose deployed length moved;
//      and the state rate one subscriber receives.
//   3. Deadman latency: a `coilsim send push --hold` client killed with
//      SIGKILL while it pushes; the time from the kill to the DEADMAN event,
//      repeated.
// Prints one JSON object. Loopback only, on its own domain (default 174).
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"

namespace coilsim::bench {
namespace {
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Window {
  std::vector<double> rtf, median_ms, max_ms;
  uint64_t overruns_start = 0, overruns_end = 0, steps_start = 0, steps_end = 0;
};

class MetricsWatch {
 public:
  MetricsWatch(int domain, const std::string& session)
      : node_(domain, session, dds::ParticipantOptions{}),
        reader_(&node_, dds::kMetricsTopic, dds::TopicKind::kMetrics, [this](const msg::Metrics& m, const auto&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!recording_) return;
          if (window_.rtf.empty()) {
            window_.overruns_start = m.overruns();
            window_.steps_start = m.step();
          }
          window_.rtf.push_back(m.real_time_factor());
          window_.median_ms.push_back(1e3 * m.step_time_median_s());
          window_.max_ms.push_back(1e3 * m.step_time_max_s());
          window_.overruns_end = m.overruns();
          window_.steps_end = m.step();
        }) {}
  bool Wait() { return reader_.matched().WaitFor(1, milliseconds(10000)); }
  Window Record(double seconds) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      window_ = Window{};
      recording_ = true;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    std::lock_guard<std::mutex> lock(mutex_);
    recording_ = false;
    return window_;
  }

 private:
  dds::Node node_;
  std::mutex mutex_;
  bool recording_ = false;
  Window window_;
  dds::Reader<msg::Metrics, msg::MetricsPubSubType> reader_;
};

// One state subscriber in a participant of its own, counting samples.
class StateSubscriber {
 public:
  StateSubscriber(int domain, const std::string& session)
      : node_(domain, session, dds::ParticipantOptions{}),
        reader_(&node_, dds::kStateTopic, dds::TopicKind::kState,
                [this](const msg::CoilState&, const auto&) { count_.fetch_add(1); }) {}
  bool Wait() { return reader_.matched().WaitFor(1, milliseconds(10000)); }
  int64_t count() const { return count_.load(); }

 private:
  dds::Node node_;
  std::atomic<int64_t> count_{0};
  dds::Reader<msg::CoilState, msg::CoilStatePubSubType> reader_;
};

nlohmann::json Summarise(const Window& w, double seconds) {
  return {{"real_time_factor_median", Median(w.rtf)},
          {"step_time_median_ms", Median(w.median_ms)},
          {"step_time_max_ms", w.max_ms.empty() ? 0.0 : *std::max_element(w.max_ms.begin(), w.max_ms.end())},
          {"steps_per_s", static_cast<double>(w.steps_end - w.steps_start) / seconds},
          {"overruns", w.overruns_end - w.overruns_start},
          {"metrics_samples", w.rtf.size()}};
}

}  // namespace

int Main(int argc, char** argv) {
  int domain = 174;
  double window_s = 10.0;
  int kills = 5;
  std::string case_path = std::string(COILSIM_CASES_DIR) + "/free-helical.json";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string name = argv[i], value = argv[i + 1];
    if (name == "--domain") domain = std::stoi(value);
    else if (name == "--window-s") window_s = std::stod(value);
    else if (name == "--kills") kills = std::stoi(value);
    else if (name == "--case") case_path = value;
    else {
      std::fprintf(stderr, "usage: coilsim_live_bench [--domain N] [--window-s S] [--kills K] [--case FILE]\n");
      return 2;
    }
  }
  const std::string session = "live-bench-" + std::to_string(getpid());
  test::ChildProcess server({COILSIM_SERVER_PATH, "--case", case_path, "--domain", std::to_string(domain),
                             "--session", session, "--no-session-log"},
                            "", test::ScratchPath("live-bench.err"));
  if (!server.started()) {
    test::KeepScratch();
    return 3;
  }
  nlohmann::json out;
  out["case"] = case_path;
  {
    MetricsWatch metrics(domain, session);
    if (!metrics.Wait()) {
      std::fprintf(stderr, "no server\n");
      test::KeepScratch();
      return 3;
    }
    std::this_thread::sleep_for(milliseconds(1000));
    out["subscribers_0"] = Summarise(metrics.Record(window_s), window_s);
    std::vector<std::unique_ptr<StateSubscriber>> subscribers;
    for (int i = 0; i < 10; ++i) subscribers.push_back(std::make_unique<StateSubscriber>(domain, session));
    for (auto& s : subscribers) s->Wait();
    std::this_thread::sleep_for(milliseconds(1000));
    std::vector<int64_t> before;
    for (auto& s : subscribers) before.push_back(s->count());
    out["subscribers_10"] = Summarise(metrics.Record(window_s), window_s);
    std::vector<double> rates;
    for (size_t i = 0; i < subscribers.size(); ++i) {
      rates.push_back(static_cast<double>(subscribers[i]->count() - before[i]) / window_s);
    }
    out["subscribers_10"]["state_rate_hz_min"] = *std::min_element(rates.begin(), rates.end());
    out["subscribers_10"]["state_rate_hz_median"] = Median(rates);
  }

  // Command-to-state latency.
  {
    dds::Node node(domain, session, dds::ParticipantOptions{});
    std::mutex mutex;
    double deployed = 0.0;
    int64_t state_count = 0;
    std::vector<std::pair<Clock::time_point, double>> samples;  // arrival, deployed length
    dds::Reader<msg::CoilState, msg::CoilStatePubSubType> reader(
        &node, dds::kStateTopic, dds::TopicKind::kState, [&](const msg::CoilState& st, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          deployed = st.deployed_length_m();
          ++state_count;
        });
    dds::Writer<msg::Command, msg::CommandPubSubType> writer(&node, dds::kCommandTopic, dds::TopicKind::kCommand);
    writer.matched().WaitFor(1, milliseconds(10000));
    reader.matched().WaitFor(1, milliseconds(10000));
    std::this_thread::sleep_for(milliseconds(500));
    uint64_t seq = 0;
    auto send = [&](msg::CommandKind kind, double value) {
      msg::Command c;
      c.session(session);
      c.client_id("latency-bench");
      c.sequence_number(++seq);
      c.kind(kind);
      c.value(value);
      c.tip_pose().orientation().w(1.0);
      writer.Write(c);
    };
    send(msg::COMMAND_REQUEST_CONTROL, 1.0);
    std::this_thread::sleep_for(milliseconds(200));
    int64_t count0 = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      count0 = state_count;
    }
    const auto rate_start = Clock::now();
    std::vector<double> latencies_ms;
    // 300 samples: with 60, the p99 was the largest sample, a single scheduling delay.
    for (int k = 0; k < 300; ++k) {
      double d0 = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        d0 = deployed;
      }
      const double v = (k % 2 == 0) ? 0.01 : -0.01;  // push, then pull back
      const Clock::time_point sent = Clock::now();
      send(msg::COMMAND_PUSH_SPEED, v);
      bool moved = false;
      while (!moved && Clock::now() - sent < milliseconds(2000)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        std::lock_guard<std::mutex> lock(mutex);
        moved = v > 0 ? deployed > d0 + 1e-12 : deployed < d0 - 1e-12;
      }
      const double ms = 1e3 * Seconds(Clock::now() - sent);
      latencies_ms.push_back(moved ? ms : -1.0);
      std::this_thread::sleep_for(milliseconds(40));
      send(msg::COMMAND_PUSH_SPEED, 0.0);
      std::this_thread::sleep_for(milliseconds(60 + 7 * (k % 5)));  // vary the phase against the state period
    }
    const double rate_s = Seconds(Clock::now() - rate_start);
    send(msg::COMMAND_RELEASE_CONTROL, 0.0);
    std::this_thread::sleep_for(milliseconds(200));
    std::vector<double> sorted = latencies_ms;
    std::sort(sorted.begin(), sorted.end());
    auto at = [&](double q) { return sorted[std::min(sorted.size() - 1, static_cast<size_t>(q * sorted.size()))]; };
    std::lock_guard<std::mutex> lock(mutex);
    out["command_to_state_ms"] = {{"samples", sorted.size()}, {"p50", at(0.5)}, {"p99", at(0.99)},
                                  {"max", sorted.back()}, {"min", sorted.front()}};
    out["subscribers_1_state_rate_hz"] = static_cast<double>(state_count - count0) / rate_s;
  }

  // Deadman latency.
  dds::Node node(domain, session, dds::ParticipantOptions{});
  std::mutex mutex;
  std::vector<std::pair<std::string, Clock::time_point>> deadman;
  double deployed_m = 0.0;
  dds::Reader<msg::Event, msg::EventPubSubType> events(
      &node, dds::kEventTopic, dds::TopicKind::kEvent, [&](const msg::Event& e, const auto&) {
        if (e.reason() != msg::REASON_DEADMAN) return;
        std::lock_guard<std::mutex> lock(mutex);
        deadman.emplace_back(e.client_id(), Clock::now());
      });
  dds::Reader<msg::CoilState, msg::CoilStatePubSubType> states(
      &node, dds::kStateTopic, dds::TopicKind::kState, [&](const msg::CoilState& s, const auto&) {
        std::lock_guard<std::mutex> lock(mutex);
        deployed_m = s.deployed_length_m();
      });
  events.matched().WaitFor(1, milliseconds(10000));
  std::vector<double> latencies;
  for (int k = 0; k < kills; ++k) {
    const std::string client = "victim-" + std::to_string(k);
    double start_m = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      start_m = deployed_m;
    }
    // Pull back on odd runs so that the coil never runs out.
    test::ChildProcess pusher({COILSIM_CLI_PATH, "send", "push", "--speed-mm-per-s", k % 2 == 0 ? "10" : "-10",
                               "--hold", "60", "--client-id", client, "--domain", std::to_string(domain), "--session",
                               session},
                              "/dev/null", "/dev/null");
    const auto deadline = Clock::now() + milliseconds(8000);
    while (Clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (std::abs(deployed_m - start_m) > 0.002) break;
      }
      std::this_thread::sleep_for(milliseconds(5));
    }
    std::this_thread::sleep_for(milliseconds(150 + 37 * k));  // kills at different phases of the assertion period
    const Clock::time_point killed = Clock::now();
    pusher.Signal(SIGKILL);
    pusher.WaitExit(milliseconds(2000));
    const auto wait_until = Clock::now() + milliseconds(5000);
    bool found = false;
    while (!found && Clock::now() < wait_until) {
      std::this_thread::sleep_for(milliseconds(2));
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& [id, at] : deadman) {
        if (id == client) {
          latencies.push_back(Seconds(at - killed));
          found = true;
        }
      }
    }
    if (!found) latencies.push_back(-1.0);
  }
  out["deadman_latency_s"] = latencies;
  out["deadman_latency_median_s"] = Median(latencies);
  out["deadman_latency_max_s"] = *std::max_element(latencies.begin(), latencies.end());
  server.Signal(SIGTERM);
  server.WaitExit(milliseconds(5000));
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace coilsim::bench

int main(int argc, char** argv) { return coilsim::bench::Main(argc, argv); }
