// coilsim record: the session's topics into an MCAP file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "coilsim/idl_text.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "coilsim/version.h"
#include "common_options.h"
#include "exit_codes.h"
#include "mcap.h"
#include "recording.h"
#include "sample_queue.h"
#include "stop_signal.h"

namespace coilsim::cli {

const std::vector<RecordedTopic>& RecordedTopics() {
  static const std::vector<RecordedTopic> topics = {
      {dds::kStateTopic, "state", "coilsim::msg::CoilState", "coil_state.idl"},
      {dds::kMetricsTopic, "metrics", "coilsim::msg::Metrics", "metrics.idl"},
      {dds::kSceneTopic, "scene", "coilsim::msg::Scene", "scene.idl"},
      {dds::kCommandTopic, "command", "coilsim::msg::Command", "command.idl"},
      {dds::kEventTopic, "event", "coilsim::msg::Event", "event.idl"},
  };
  return topics;
}

std::string SchemaText(const RecordedTopic& topic) {
  std::string geometry, own;
  for (const auto& file : dds::IdlFiles()) {
    if (std::string(file.name) == "geometry.idl") geometry = file.text;
    if (std::string(file.name) == topic.idl_file) own = file.text;
  }
  std::istringstream in(own);
  std::string out = geometry + "\n", line;
  while (std::getline(in, line)) {
    if (line.rfind("#include", 0) != 0) out += line + "\n";
  }
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Captured {
  size_t topic = 0;  // index into RecordedTopics()
  std::vector<uint8_t> cdr;
  uint64_t log_time_ns = 0, publish_time_ns = 0;
};

uint64_t NowNs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

uint64_t SourceNs(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& t = info.source_timestamp;
  const int64_t ns = static_cast<int64_t>(t.seconds()) * 1000000000LL + static_cast<int64_t>(t.nanosec());
  return ns > 0 ? static_cast<uint64_t>(ns) : 0;
}

// One reader per recorded topic; each callback serialises and queues.
class Recorder {
 public:
  Recorder(dds::Node* node, const std::set<std::string>& topics, SampleQueue<Captured>* queue) : queue_(queue) {
    const auto& all = RecordedTopics();
    for (size_t i = 0; i < all.size(); ++i) {
      if (topics.count(all[i].short_name) == 0) continue;
      switch (i) {
        case 0: Open<msg::CoilState, msg::CoilStatePubSubType>(node, i, dds::TopicKind::kState); break;
        case 1: Open<msg::Metrics, msg::MetricsPubSubType>(node, i, dds::TopicKind::kMetrics); break;
        case 2: Open<msg::Scene, msg::ScenePubSubType>(node, i, dds::TopicKind::kScene); break;
        case 3: Open<msg::Command, msg::CommandPubSubType>(node, i, dds::TopicKind::kCommand); break;
        case 4: Open<msg::Event, msg::EventPubSubType>(node, i, dds::TopicKind::kEvent); break;
        default: break;
      }
    }
  }

 private:
  template <typename T, typename PubSubType>
  void Open(dds::Node* node, size_t index, dds::TopicKind kind) {
    auto reader = std::make_shared<dds::Reader<T, PubSubType>>(
        node, RecordedTopics()[index].topic, kind,
        [this, index](const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
          Captured c;
          c.topic = index;
          c.log_time_ns = NowNs();
          c.publish_time_ns = SourceNs(info);
          if (c.publish_time_ns == 0) c.publish_time_ns = c.log_time_ns;
          c.cdr = ToCdr<T, PubSubType>(sample);
          queue_->Push(std::move(c));
        });
    readers_.push_back(reader);
  }

  SampleQueue<Captured>* queue_;
  std::vector<std::shared_ptr<void>> readers_;
};

std::vector<OptionSpec> RecordOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"out", "FILE", "the MCAP file to write (required)"},
      {"duration", "S", "stop after S seconds (default: until Ctrl-C / SIGTERM)"},
      {"topics", "LIST", "comma-separated subset of state,metrics,scene,command,event (default all)"},
      {"json", "", "print the summary as one JSON object"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

}  // namespace

int RunRecord(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, RecordOptionSpecs());
  if (parsed.help()) {
    std::cout << "Usage: coilsim record --out FILE.mcap [OPTIONS]\n\n"
                 "Records the session's topics into an MCAP file: one channel per topic, the IDL text as\n"
                 "the schema (omgidl), each sample CDR-encoded (cdr), log time = arrival, publish time =\n"
                 "the writer's timestamp; chunks with message indexes, and a summary with statistics.\n"
                 "The scene is received even when it was published before the recorder started.\n"
                 "Ends on Ctrl-C / SIGTERM or after --duration, then prints the message counts.\n\nOptions:\n"
              << FormatOptions(RecordOptionSpecs());
    return kExitOk;
  }
  if (!parsed.positionals().empty()) throw UsageError("unexpected argument '" + parsed.positionals()[0] + "'");
  const std::string out_path = parsed.Required("out");
  const CommonOptions common = ReadCommonOptions(parsed);
  std::set<std::string> topics;
  if (const auto text = parsed.Value("topics")) {
    for (const auto& item : SplitList(*text, ',')) {
      const auto& all = RecordedTopics();
      if (std::none_of(all.begin(), all.end(), [&](const RecordedTopic& t) { return item == t.short_name; })) {
        throw UsageError("--topics: unknown topic '" + item + "', expected state, metrics, scene, command or event");
      }
      topics.insert(item);
    }
  } else {
    for (const auto& t : RecordedTopics()) topics.insert(t.short_name);
  }
  const std::optional<Clock::time_point> end = ReadDeadline(parsed, "duration");

  McapWriter writer;
  std::string error;
  if (!writer.Open(out_path, "", std::string("coilsim ") + kVersion, &error)) {
    std::cerr << "coilsim record: " << error << '\n';
    return kExitDdsError;
  }
  std::vector<uint16_t> channel(RecordedTopics().size(), 0);
  for (size_t i = 0; i < RecordedTopics().size(); ++i) {
    const RecordedTopic& t = RecordedTopics()[i];
    if (topics.count(t.short_name) == 0) continue;
    const uint16_t schema = writer.AddSchema(t.type_name, "omgidl", SchemaText(t));
    channel[i] = writer.AddChannel(schema, t.topic, "cdr", {{"session", common.session}});
  }

  const StopOnSignal stop;
  SampleQueue<Captured> queue(1 << 16);
  std::vector<uint64_t> counts(RecordedTopics().size(), 0);
  {
    const std::unique_ptr<dds::Node> node = OpenNode(common, "coilsim-record");
    Recorder recorder(node.get(), topics, &queue);
    std::cerr << "coilsim record: recording session '" << common.session << "' on domain " << common.domain
              << " into " << out_path << '\n';
    while (!stop.requested() && (!end || Clock::now() < *end)) {
      const auto wake = Clock::now() + std::chrono::milliseconds(100);
      while (const auto c = queue.PopUntil(end ? std::min(wake, *end) : wake)) {
        writer.Write(channel[c->topic], static_cast<uint32_t>(++counts[c->topic]), c->log_time_ns, c->publish_time_ns,
                     c->cdr.data(), c->cdr.size());
        if (stop.requested()) break;
      }
    }
  }  // readers and participant gone: nothing more arrives
  while (const auto c = queue.PopUntil(Clock::now())) {
    writer.Write(channel[c->topic], static_cast<uint32_t>(++counts[c->topic]), c->log_time_ns, c->publish_time_ns,
                 c->cdr.data(), c->cdr.size());
  }
  const bool closed = writer.Close(&error);
  nlohmann::json summary = {{"file", out_path}, {"messages", writer.statistics().message_count},
                            {"dropped", queue.dropped()}};
  for (size_t i = 0; i < RecordedTopics().size(); ++i) {
    if (channel[i] != 0) summary["channels"][RecordedTopics()[i].topic] = counts[i];
  }
  if (parsed.Has("json")) {
    std::cout << summary.dump() << std::endl;
  } else {
    std::cout << "recorded " << summary["messages"] << " messages into " << out_path << ":";
    for (const auto& [topic, count] : summary["channels"].items()) std::cout << ' ' << topic << '=' << count;
    std::cout << std::endl;
  }
  if (!closed) {
    std::cerr << "coilsim record: " << error << '\n';
    return kExitDdsError;
  }
  return kExitOk;
}

}  // namespace coilsim::cli
