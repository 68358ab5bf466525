#include "coilsim/dds_node.h"

namespace coilsim::dds {
namespace fdds = eprosima::fastdds::dds;

Node::Node(int domain_id, std::string session, const ParticipantOptions& options)
    : domain_id_(domain_id), session_(std::move(session)) {
  if (domain_id < 0 || domain_id > 232) {
    throw DdsError("DDS domain id must be within 0..232, got " + std::to_string(domain_id));
  }
  if (session_.empty()) throw DdsError("the session name must not be empty");
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain_id), MakeParticipantQos(options));
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain_id));
  }
}

Node::~Node() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Publisher* Node::publisher() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (publisher_ == nullptr) {
    publisher_ = participant_->create_publisher(MakePublisherQos(session_));
    if (publisher_ == nullptr) throw DdsError("cannot create a DDS publisher");
  }
  return publisher_;
}

fdds::Subscriber* Node::subscriber() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (subscriber_ == nullptr) {
    subscriber_ = participant_->create_subscriber(MakeSubscriberQos(session_));
    if (subscriber_ == nullptr) throw DdsError("cannot create a DDS subscriber");
  }
  return subscriber_;
}

eprosima::fastrtps::types::ReturnCode_t Node::ReturnCode_OK() {
  return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

fdds::Topic* Node::FindOrCreateTopic(const std::string& name, const std::string& type_name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto* existing = participant_->lookup_topicdescription(name)) {
    auto* topic = dynamic_cast<fdds::Topic*>(existing);
    if (topic == nullptr) throw DdsError("DDS name " + name + " is not a topic");
    return topic;
  }
  auto* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create DDS topic " + name);
  return topic;
}

}  // namespace coilsim::dds
