#pragma once
// The one place where coilsim's DDS topics, their QoS and the participant
// transport are defined. The server and every client build their entities
// from these functions, so the two ends always agree.
//
// Topics (see docs/topics.md):
//   coilsim/state    CoilState  best effort, keep last 1, volatile
//   coilsim/metrics  Metrics    reliable, keep last 10, volatile
//   coilsim/scene    Scene      reliable, keep last 1, transient local
//   coilsim/command  Command    reliable, keep last 64, volatile, liveliness manual by topic, lease 0.4 s
//   coilsim/event    Event      reliable, keep last 64, volatile
// A session name becomes a DDS partition ("coilsim.<session>"), so that several
// servers can share one domain without hearing each other.
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

namespace coilsim::dds {

inline constexpr const char* kStateTopic = "coilsim/state";
inline constexpr const char* kMetricsTopic = "coilsim/metrics";
inline constexpr const char* kSceneTopic = "coilsim/scene";
inline constexpr const char* kCommandTopic = "coilsim/command";
inline constexpr const char* kEventTopic = "coilsim/event";

enum class TopicKind { kState, kMetrics, kScene, kCommand, kEvent };

// Liveliness of command writers (MANUAL_BY_TOPIC): every command writer
// asserts it every kCommandLivelinessAssertS from a thread of its own
// (dds::Writer); the server's deadman fires when a controlling client's
// writer misses the lease (issue: at most 0.5 s).
inline constexpr double kCommandLivelinessLeaseS = 0.4;   // s
inline constexpr double kCommandLivelinessAssertS = 0.1;  // s

enum class Transport {
  kLoopback,  // UDPv4 on 127.0.0.1 only, unicast discovery (tests, one machine)
  kLan,       // Fast DDS defaults: UDPv4 on every interface + shared memory, multicast discovery
};

// Parses "loopback" or "lan"; returns false on anything else.
bool ParseTransport(const std::string& text, Transport* out);
const char* TransportName(Transport transport);

struct ParticipantOptions {
  std::string name = "coilsim";
  Transport transport = Transport::kLoopback;
  // Participant announcement period; short so that late joiners match quickly
  // (see ../shared/notes/fastdds.md: the default 3 s caused long waits).
  double announcement_period_s = 0.25;  // s
  double lease_duration_s = 2.0;        // s, participant lease
};

eprosima::fastdds::dds::DomainParticipantQos MakeParticipantQos(const ParticipantOptions& options);

// The DDS partition that carries a session's topics.
std::string SessionPartition(const std::string& session);

eprosima::fastdds::dds::PublisherQos MakePublisherQos(const std::string& session);
eprosima::fastdds::dds::SubscriberQos MakeSubscriberQos(const std::string& session);
eprosima::fastdds::dds::DataWriterQos MakeWriterQos(TopicKind topic);
eprosima::fastdds::dds::DataReaderQos MakeReaderQos(TopicKind topic);

}  // namespace coilsim::dds
