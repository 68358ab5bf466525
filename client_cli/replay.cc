// coilsim replay: republishes a recording's commands against a server (a
// rehearsal re-run), or its scene, state and metrics for viewers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "common_options.h"
#include "exit_codes.h"
#include "mcap.h"
#include "recording.h"
#include "stop_signal.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<OptionSpec> ReplayOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"speed", "K", "play K times faster than recorded (default 1; 0 = as fast as possible)"},
      {"what", "KIND", "commands (default): send the recorded commands to a server;\n"
                       "                       state: publish the recorded scene, state and metrics for viewers"},
      {"timeout", "S", "seconds to wait for a server (commands) or a viewer (state), default 10"},
      {"json", "", "print the summary as one JSON object"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

struct Timed {
  uint64_t log_time_ns;
  size_t topic;  // index into RecordedTopics()
  std::vector<uint8_t> cdr;
};

// Sleeps until the recorded time `t_ns` (relative to `first_ns`) at `speed`.
void WaitFor(uint64_t t_ns, uint64_t first_ns, double speed, Clock::time_point start) {
  if (speed <= 0.0) return;
  const double at_s = 1e-9 * static_cast<double>(t_ns - first_ns) / speed;
  std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(at_s)));
}

}  // namespace

int RunReplay(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, ReplayOptionSpecs());
  if (parsed.help()) {
    std::cout << "Usage: coilsim replay FILE.mcap [OPTIONS]\n\n"
                 "Replays a recording made by `coilsim record` on the session given by --session:\n"
                 "  --what commands  the recorded commands, at their recorded pace (or --speed K times\n"
                 "                   faster), to a server, which checks and answers them as it would a\n"
                 "                   live client's (a fresh server replays a rehearsal; for a bit-exact\n"
                 "                   re-run use the server's session log: coilsim-server --replay);\n"
                 "  --what state     the recorded scene, state and metrics, to viewers (monitor, export).\n\n"
                 "Options:\n"
              << FormatOptions(ReplayOptionSpecs());
    return kExitOk;
  }
  if (parsed.positionals().size() != 1) throw UsageError("expected one FILE.mcap");
  const std::string path = parsed.positionals()[0];
  const CommonOptions common = ReadCommonOptions(parsed);
  double speed = 1.0;
  if (const auto text = parsed.Value("speed")) {
    speed = ParseNumber(*text, "--speed");
    if (!std::isfinite(speed) || speed < 0.0) throw UsageError("--speed: expected a number >= 0, got '" + *text + "'");
  }
  const std::string what = parsed.Value("what").value_or("commands");
  if (what != "commands" && what != "state") throw UsageError("--what: expected commands or state, got '" + what + "'");
  double timeout_s = 10.0;
  if (const auto text = parsed.Value("timeout")) {
    timeout_s = ParseNumber(*text, "--timeout");
    if (!std::isfinite(timeout_s) || timeout_s < 0.0) throw UsageError("--timeout: expected seconds >= 0");
  }

  McapReader reader;
  std::string error;
  if (!reader.Open(path, &error)) {
    std::cerr << "coilsim replay: " << error << '\n';
    return kExitUsage;
  }
  const std::set<std::string> wanted =
      what == "commands" ? std::set<std::string>{"command"} : std::set<std::string>{"scene", "state", "metrics"};
  std::vector<Timed> messages;
  const bool read_ok = reader.ReadMessages(
      [&](const McapMessage& m) {
        const McapChannel& channel = reader.channels().at(m.channel_id);
        const auto& topics = RecordedTopics();
        for (size_t i = 0; i < topics.size(); ++i) {
          if (channel.topic == topics[i].topic && wanted.count(topics[i].short_name) != 0) {
            messages.push_back({m.log_time_ns, i, std::vector<uint8_t>(m.data, m.data + m.size)});
          }
        }
      },
      &error);
  if (!read_ok) {
    std::cerr << "coilsim replay: " << error << '\n';
    return kExitUsage;
  }
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Timed& a, const Timed& b) { return a.log_time_ns < b.log_time_ns; });
  if (messages.empty()) {
    std::cerr << "coilsim replay: " << path << " has no " << what << " messages\n";
    return kExitUsage;
  }

  const StopOnSignal stop;
  const std::unique_ptr<dds::Node> node = OpenNode(common, "coilsim-replay");
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  const auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  };
  nlohmann::json summary = {{"file", path}, {"what", what}, {"published", 0}};
  if (what == "commands") {
    std::mutex mutex;
    std::set<std::pair<std::string, uint64_t>> sent;
    int accepted = 0, rejected = 0;
    dds::Reader<msg::Event, msg::EventPubSubType> events(
        node.get(), dds::kEventTopic, dds::TopicKind::kEvent, [&](const msg::Event& e, const auto&) {
          std::lock_guard<std::mutex> lock(mutex);
          if (sent.count({e.client_id(), e.sequence_number()}) == 0) return;
          (e.accepted() ? accepted : rejected) += 1;
        });
    dds::Writer<msg::Command, msg::CommandPubSubType> writer(node.get(), dds::kCommandTopic, dds::TopicKind::kCommand);
    if (!writer.matched().WaitFor(1, left()) || !events.matched().WaitFor(1, left())) {
      std::cerr << "coilsim replay: no server on domain " << common.domain << ", session '" << common.session << "'\n";
      return kExitTimeout;
    }
    const auto start = Clock::now();
    int published = 0;
    for (const Timed& m : messages) {
      if (stop.requested()) break;
      msg::Command command;
      if (!FromCdr<msg::Command, msg::CommandPubSubType>(m.cdr.data(), m.cdr.size(), &command)) continue;
      WaitFor(m.log_time_ns, messages.front().log_time_ns, speed, start);
      command.session(common.session);
      {
        std::lock_guard<std::mutex> lock(mutex);
        sent.insert({command.client_id(), command.sequence_number()});
      }
      writer.Write(command);
      ++published;
    }
    // Answers to the last commands.
    const auto wait_end = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < wait_end) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (accepted + rejected >= published) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard<std::mutex> lock(mutex);
    summary["published"] = published;
    summary["accepted"] = accepted;
    summary["rejected"] = rejected;
    summary["unanswered"] = published - accepted - rejected;
  } else {
    dds::Writer<msg::Scene, msg::ScenePubSubType> scene(node.get(), dds::kSceneTopic, dds::TopicKind::kScene);
    dds::Writer<msg::CoilState, msg::CoilStatePubSubType> state(node.get(), dds::kStateTopic, dds::TopicKind::kState);
    dds::Writer<msg::Metrics, msg::MetricsPubSubType> metrics(node.get(), dds::kMetricsTopic, dds::TopicKind::kMetrics);
    if (!state.matched().WaitFor(1, left())) {
      std::cerr << "coilsim replay: no viewer subscribed to the state of session '" << common.session << "'\n";
      return kExitTimeout;
    }
    const auto start = Clock::now();
    int published = 0;
    for (const Timed& m : messages) {
      if (stop.requested()) break;
      WaitFor(m.log_time_ns, messages.front().log_time_ns, speed, start);
      bool ok = false;
      if (m.topic == 2) {
        msg::Scene s;
        ok = FromCdr<msg::Scene, msg::ScenePubSubType>(m.cdr.data(), m.cdr.size(), &s);
        s.session(common.session);
        ok = ok && scene.Write(s);
      } else if (m.topic == 0) {
        msg::CoilState s;
        ok = FromCdr<msg::CoilState, msg::CoilStatePubSubType>(m.cdr.data(), m.cdr.size(), &s);
        s.session(common.session);
        ok = ok && state.Write(s);
      } else if (m.topic == 1) {
        msg::Metrics s;
        ok = FromCdr<msg::Metrics, msg::MetricsPubSubType>(m.cdr.data(), m.cdr.size(), &s);
        s.session(common.session);
        ok = ok && metrics.Write(s);
      }
      if (ok) ++published;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the last samples go out
    summary["published"] = published;
  }
  if (parsed.Has("json")) {
    std::cout << summary.dump() << std::endl;
  } else {
    std::cout << "replayed " << summary["published"] << " " << what << " messages of " << path;
    if (what == "commands") {
      std::cout << ": " << summary["accepted"] << " accepted, " << summary["rejected"] << " rejected, "
                << summary["unanswered"] << " unanswered";
    }
    std::cout << std::endl;
  }
  return what == "commands" && summary["rejected"].get<int>() > 0 ? kExitRejected : kExitOk;
}

}  // namespace coilsim::cli
