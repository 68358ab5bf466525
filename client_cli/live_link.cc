#include "live_link.h"

#include <thread>

namespace coilsim::cli {
namespace {

constexpr size_t kEventQueueCapacity = 1024;

uint64_t SequenceNumberNow() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count());
}

StateSummary Summarise(const msg::CoilState& s) {
  StateSummary out;
  out.step = s.step();
  out.sim_time_s = s.sim_time_s();
  out.coil_index = s.coil_index();
  out.deployed_length_m = s.deployed_length_m();
  out.coil_length_m = s.coil_length_m();
  out.contact_count = s.contact_count();
  out.paused = s.paused();
  out.detached = s.detached();
  out.catheter_tip = s.catheter_tip();
  out.received = std::chrono::steady_clock::now();
  return out;
}

}  // namespace

LiveLink::LiveLink(const CommonOptions& options, const std::string& role)
    : options_(options),
      next_sequence_(SequenceNumberNow()),
      events_(kEventQueueCapacity),
      states_(1),
      metrics_(1),
      node_(OpenNode(options, role)) {
  // Readers before the writer: an answer cannot be lost to discovery.
  event_reader_ = std::make_unique<EventReader>(node_.get(), dds::kEventTopic, dds::TopicKind::kEvent,
                                                [this](const msg::Event& e, const auto&) { events_.Push(e); });
  state_reader_ = std::make_unique<StateReader>(node_.get(), dds::kStateTopic, dds::TopicKind::kState,
                                                [this](const msg::CoilState& s, const auto&) { states_.Push(Summarise(s)); });
  metrics_reader_ = std::make_unique<MetricsReader>(node_.get(), dds::kMetricsTopic, dds::TopicKind::kMetrics,
                                                    [this](const msg::Metrics& m, const auto&) { metrics_.Push(m); });
  writer_ = std::make_unique<CommandWriter>(node_.get(), dds::kCommandTopic, dds::TopicKind::kCommand);
}

LiveLink::~LiveLink() {
  writer_.reset();
  metrics_reader_.reset();
  state_reader_.reset();
  event_reader_.reset();
  node_.reset();
}

bool LiveLink::ServerSeen() {
  return writer_->matched().count() >= 1 && event_reader_->matched().count() >= 1 &&
         state_reader_->matched().count() >= 1 && LatestState().has_value();
}

bool LiveLink::WaitServer(Clock::time_point deadline) {
  while (!ServerSeen()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

msg::Command LiveLink::Make(msg::CommandKind kind, double value) {
  msg::Command command;
  command.session(options_.session);
  command.client_id(options_.client_id);
  command.sequence_number(next_sequence_++);
  command.kind(kind);
  command.value(value);
  command.tip_pose().orientation().w(1.0);
  return command;
}

bool LiveLink::Write(const msg::Command& command) { return writer_->Write(command); }

const std::optional<StateSummary>& LiveLink::LatestState() {
  if (auto s = states_.PopUntil(Clock::now())) latest_state_ = std::move(s);
  return latest_state_;
}

const std::optional<msg::Metrics>& LiveLink::LatestMetrics() {
  if (auto m = metrics_.PopUntil(Clock::now())) latest_metrics_ = std::move(m);
  return latest_metrics_;
}

bool LiveLink::Answers(const msg::Event& event, uint64_t sequence_number) const {
  return event.client_id() == options_.client_id && event.sequence_number() == sequence_number;
}

bool LiveLink::IsNoticeToUs(const msg::Event& event) const {
  return event.client_id() == options_.client_id && event.sequence_number() == 0;
}

}  // namespace coilsim::cli
