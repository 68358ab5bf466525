#pragma once
// A client's link to one live server session, shared by `coilsim control` and
// `coilsim gesture`: a command writer, and readers of the event, state and
// metrics topics whose callbacks only hand a copy to the caller's thread
// (SampleQueue). Sequence numbers start at the microseconds since the epoch,
// so that they keep increasing across invocations with one client id.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "common_options.h"
#include "sample_queue.h"

namespace coilsim::cli {

// The scalar part of a CoilState (the node arrays are not needed by these
// clients), with the time it arrived.
struct StateSummary {
  uint64_t step = 0;
  double sim_time_s = 0.0;          // s
  uint32_t coil_index = 0;
  double deployed_length_m = 0.0;   // m
  double coil_length_m = 0.0;       // m
  uint32_t contact_count = 0;
  bool paused = false;
  bool detached = false;
  msg::Pose catheter_tip;           // m / 1, in W
  std::chrono::steady_clock::time_point received;
};

class LiveLink {
 public:
  using Clock = std::chrono::steady_clock;

  // Opens the participant (named `role`) and the endpoints. Throws dds::DdsError.
  LiveLink(const CommonOptions& options, const std::string& role);
  ~LiveLink();
  LiveLink(const LiveLink&) = delete;
  LiveLink& operator=(const LiveLink&) = delete;

  // True once the command writer and the event and state readers have matched
  // the server and a first state has arrived; false at `deadline`.
  bool WaitServer(Clock::time_point deadline);
  // The same test without waiting (for a loop that polls).
  bool ServerSeen();

  // A command of this session and client with the next sequence number (tip
  // pose: identity at the origin unless set by the caller).
  msg::Command Make(msg::CommandKind kind, double value = 0.0);
  // Queues the command for sending; false when DDS refused it.
  bool Write(const msg::Command& command);

  // The oldest event not yet taken (every client's, and notices), or nullopt
  // at `deadline`.
  std::optional<msg::Event> NextEvent(Clock::time_point deadline) { return events_.PopUntil(deadline); }
  // Takes the newest state and metrics if new ones arrived; returns the newest seen.
  const std::optional<StateSummary>& LatestState();
  const std::optional<msg::Metrics>& LatestMetrics();

  // Whether `event` answers our command `sequence_number`, or is a notice to
  // this client (sequence number 0).
  bool Answers(const msg::Event& event, uint64_t sequence_number) const;
  bool IsNoticeToUs(const msg::Event& event) const;

  const CommonOptions& options() const { return options_; }

 private:
  using CommandWriter = dds::Writer<msg::Command, msg::CommandPubSubType>;
  using EventReader = dds::Reader<msg::Event, msg::EventPubSubType>;
  using StateReader = dds::Reader<msg::CoilState, msg::CoilStatePubSubType>;
  using MetricsReader = dds::Reader<msg::Metrics, msg::MetricsPubSubType>;

  CommonOptions options_;
  uint64_t next_sequence_;
  SampleQueue<msg::Event> events_;
  SampleQueue<StateSummary> states_;    // capacity 1: only the newest matters
  SampleQueue<msg::Metrics> metrics_;   // capacity 1
  std::optional<StateSummary> latest_state_;
  std::optional<msg::Metrics> latest_metrics_;
  // DDS entities last, readers and writer before the node they come from.
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<EventReader> event_reader_;
  std::unique_ptr<StateReader> state_reader_;
  std::unique_ptr<MetricsReader> metrics_reader_;
  std::unique_ptr<CommandWriter> writer_;
};

}  // namespace coilsim::cli
