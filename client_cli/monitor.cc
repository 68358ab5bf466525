#include "monitor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include "common_options.h"
#include "exit_codes.h"
#include "json_convert.h"
#include "sample_queue.h"
#include "stop_signal.h"
#include "text_format.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;
using Sample = std::variant<msg::CoilState, msg::Scene, msg::Metrics, msg::Event>;
using StateReader = dds::Reader<msg::CoilState, msg::CoilStatePubSubType>;
using SceneReader = dds::Reader<msg::Scene, msg::ScenePubSubType>;
using MetricsReader = dds::Reader<msg::Metrics, msg::MetricsPubSubType>;
using EventReader = dds::Reader<msg::Event, msg::EventPubSubType>;

constexpr size_t kQueueCapacity = 1024;
// How often the main thread looks at the stop flag when no sample arrives.
constexpr std::chrono::milliseconds kStopPollPeriod{100};
const char* const kAllTopics[] = {"state", "metrics", "event", "scene"};

std::vector<OptionSpec> MonitorOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"json", "", "one JSON object per line instead of text"},
      {"duration", "S", "stop after S seconds (default: until Ctrl-C / SIGTERM)"},
      {"topics", "LIST", "comma-separated subset of state,metrics,event,scene (default all)"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

std::set<std::string> ReadTopics(const ParsedArgs& args) {
  const auto text = args.Value("topics");
  if (!text) return {std::begin(kAllTopics), std::end(kAllTopics)};
  std::set<std::string> topics;
  for (const auto& item : SplitList(*text, ',')) {
    const bool known = std::find(std::begin(kAllTopics), std::end(kAllTopics), item) != std::end(kAllTopics);
    if (!known) throw UsageError("--topics: unknown topic '" + item + "', expected state, metrics, event or scene");
    topics.insert(item);
  }
  return topics;
}

// The readers of the chosen topics; each callback only queues a copy.
struct Readers {
  std::unique_ptr<StateReader> state;
  std::unique_ptr<SceneReader> scene;
  std::unique_ptr<MetricsReader> metrics;
  std::unique_ptr<EventReader> event;
};

Readers OpenReaders(dds::Node* node, const std::set<std::string>& topics, SampleQueue<Sample>* queue) {
  const auto enqueue = [queue](const auto& sample, const auto&) { queue->Push(Sample(sample)); };
  Readers readers;
  if (topics.count("state") != 0) {
    readers.state = std::make_unique<StateReader>(node, dds::kStateTopic, dds::TopicKind::kState, enqueue);
  }
  if (topics.count("scene") != 0) {
    readers.scene = std::make_unique<SceneReader>(node, dds::kSceneTopic, dds::TopicKind::kScene, enqueue);
  }
  if (topics.count("metrics") != 0) {
    readers.metrics = std::make_unique<MetricsReader>(node, dds::kMetricsTopic, dds::TopicKind::kMetrics, enqueue);
  }
  if (topics.count("event") != 0) {
    readers.event = std::make_unique<EventReader>(node, dds::kEventTopic, dds::TopicKind::kEvent, enqueue);
  }
  return readers;
}

}  // namespace

std::string MonitorHelp() {
  std::ostringstream out;
  out << "Usage: coilsim monitor [OPTIONS]\n\n"
         "Prints the samples published on a session, one line each, as they arrive:\n"
         "  state    step, sim_time_s, deployed_length_m, node count, contacts\n"
         "  scene    case name, vertex / triangle counts, coil count (the last scene is\n"
         "           received even if it was published before the monitor started)\n"
         "  metrics  CESR, packing density, neck coverage, real-time factor\n"
         "  event    answers to commands and server notices\n\n"
         "Options:\n"
      << FormatOptions(MonitorOptionSpecs());
  return out.str();
}

int RunMonitor(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, MonitorOptionSpecs());
  if (parsed.help()) {
    std::cout << MonitorHelp();
    return kExitOk;
  }
  if (!parsed.positionals().empty()) throw UsageError("unexpected argument '" + parsed.positionals()[0] + "'");
  const CommonOptions common = ReadCommonOptions(parsed);
  const std::set<std::string> topics = ReadTopics(parsed);
  const bool json = parsed.Has("json");
  const std::optional<Clock::time_point> end = ReadDeadline(parsed, "duration");

  const StopOnSignal stop;
  const std::unique_ptr<dds::Node> node = OpenNode(common, "coilsim-monitor");
  SampleQueue<Sample> queue(kQueueCapacity);
  const Readers readers = OpenReaders(node.get(), topics, &queue);

  const auto print = [json](const auto& sample) {
    std::cout << (json ? ToJson(sample).dump() : FormatLine(sample)) << std::endl;
  };
  while (!stop.requested()) {
    auto wake = Clock::now() + kStopPollPeriod;
    if (end) {
      if (Clock::now() >= *end) break;
      wake = std::min(wake, *end);
    }
    if (const auto sample = queue.PopUntil(wake)) std::visit(print, *sample);
  }
  if (queue.dropped() != 0) {
    std::cerr << "coilsim monitor: " << queue.dropped() << " samples dropped (output too slow)\n";
  }
  return kExitOk;
}

}  // namespace coilsim::cli
