#include "coilsim/dds_profile.h"

#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace coilsim::dds {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

Duration_t ToDuration(double seconds) {
  const auto whole = static_cast<int32_t>(seconds);
  const auto nanos = static_cast<uint32_t>((seconds - whole) * 1e9);
  return Duration_t(whole, nanos);
}

}  // namespace

bool ParseTransport(const std::string& text, Transport* out) {
  if (text == "loopback") {
    *out = Transport::kLoopback;
    return true;
  }
  if (text == "lan") {
    *out = Transport::kLan;
    return true;
  }
  return false;
}

const char* TransportName(Transport transport) {
  return transport == Transport::kLoopback ? "loopback" : "lan";
}

fdds::DomainParticipantQos MakeParticipantQos(const ParticipantOptions& options) {
  fdds::DomainParticipantQos qos;
  qos.name(options.name);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = ToDuration(options.lease_duration_s);
  discovery.leaseDuration_announcementperiod = ToDuration(options.announcement_period_s);
  if (options.transport == Transport::kLoopback) {
    // UDP on the loopback interface only; discovery by unicast to the
    // participant ports of 127.0.0.1. The default of 4 peers per locator
    // would leave a fifth participant undiscovered (../shared/notes/fastdds.md),
    // so the range covers 10 subscribers plus the server and the tools.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = 32;
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    eprosima::fastrtps::rtps::Locator_t unicast;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(unicast, 127, 0, 0, 1);
    qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(unicast);
    qos.wire_protocol().default_unicast_locator_list.push_back(unicast);
  }
  return qos;
}

std::string SessionPartition(const std::string& session) { return "coilsim." + session; }

fdds::PublisherQos MakePublisherQos(const std::string& session) {
  fdds::PublisherQos qos;
  qos.partition().push_back(SessionPartition(session).c_str());
  return qos;
}

fdds::SubscriberQos MakeSubscriberQos(const std::string& session) {
  fdds::SubscriberQos qos;
  qos.partition().push_back(SessionPartition(session).c_str());
  return qos;
}

namespace {

struct EndpointPolicy {
  fdds::ReliabilityQosPolicyKind reliability;
  fdds::DurabilityQosPolicyKind durability;
  int32_t depth;
};

EndpointPolicy PolicyOf(TopicKind topic) {
  switch (topic) {
    case TopicKind::kState:
      return {fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1};
    case TopicKind::kMetrics:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 10};
    case TopicKind::kScene:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1};
    case TopicKind::kCommand:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 64};
    case TopicKind::kEvent:
      return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 64};
  }
  return {fdds::RELIABLE_RELIABILITY_QOS, fdds::VOLATILE_DURABILITY_QOS, 1};
}

template <typename Qos>
void ApplyPolicy(TopicKind topic, Qos* qos) {
  const EndpointPolicy policy = PolicyOf(topic);
  qos->reliability().kind = policy.reliability;
  qos->durability().kind = policy.durability;
  qos->history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos->history().depth = policy.depth;
  if (topic == TopicKind::kCommand) {
    // MANUAL_BY_TOPIC, asserted by each command writer (dds_node.h): with
    // AUTOMATIC, Fast DDS 2.9 lets any live writer of another participant
    // assert all of them (eProsima/Fast-DDS#4373, fixed after 2.9), so a
    // killed client was only noticed at the participant lease.
    qos->liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos->liveliness().lease_duration = ToDuration(kCommandLivelinessLeaseS);
  }
}

}  // namespace

fdds::DataWriterQos MakeWriterQos(TopicKind topic) {
  fdds::DataWriterQos qos;
  ApplyPolicy(topic, &qos);
  // Reliable writers announce heartbeats every 100 ms (the 3 s default made a
  // lost first command wait up to 3 s for its repair).
  qos.reliable_writer_qos().times.heartbeatPeriod = ToDuration(0.1);
  // The scene (a wall mesh of up to megabytes, fragmented) is written
  // asynchronously so that its write never blocks the simulation loop on the
  // network. Every other topic is written synchronously: its samples are
  // small (a 201-node state is 11 KB, one UDP datagram), a write costs
  // 40-110 us, and the asynchronous thread added milliseconds of latency
  // between a command and the state that reflects it (coilsim_live_bench).
  qos.publish_mode().kind =
      topic == TopicKind::kScene ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

fdds::DataReaderQos MakeReaderQos(TopicKind topic) {
  fdds::DataReaderQos qos;
  ApplyPolicy(topic, &qos);
  return qos;
}

}  // namespace coilsim::dds
