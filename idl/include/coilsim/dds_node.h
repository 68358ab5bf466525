#pragma once
// A DDS participant bound to one session, and typed writers and readers built
// from the QoS in dds_profile.h. One small class per role, as in the Fast DDS
// examples: a Node owns the participant; Writer<T> and Reader<T> own one
// endpoint each. Reader callbacks run on a DDS thread and must only hand the
// sample over (e.g. push it into a queue). Writers and readers must be
// destroyed before the Node they were made from (declare the Node first).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "coilsim/dds_profile.h"

namespace coilsim::dds {

// Thrown only at set-up (entity creation), never from inside a loop.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Node {
 public:
  Node(int domain_id, std::string session, const ParticipantOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& session() const { return session_; }
  int domain_id() const { return domain_id_; }
  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher();
  eprosima::fastdds::dds::Subscriber* subscriber();

  // Registers PubSubType (once) and returns the topic `name` of that type.
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* TopicFor(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new PubSubType());
    const std::string type_name = type.get_type_name();
    if (participant_->find_type(type_name).empty()) {
      if (type.register_type(participant_) != ReturnCode_OK()) {
        throw DdsError("cannot register DDS type " + type_name);
      }
    }
    return FindOrCreateTopic(name, type_name);
  }

 private:
  static eprosima::fastrtps::types::ReturnCode_t ReturnCode_OK();
  eprosima::fastdds::dds::Topic* FindOrCreateTopic(const std::string& name, const std::string& type_name);

  int domain_id_;
  std::string session_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
};

// Counts matched endpoints; shared by writers and readers.
class MatchCounter {
 public:
  int count() const { return count_.load(); }
  void set(int value) { count_.store(value); }
  // Waits until at least `n` endpoints match, or the timeout passes.
  bool WaitFor(int n, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (count_.load() < n) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  std::atomic<int> count_{0};
};

// Asserts a writer's MANUAL_BY_TOPIC liveliness every `period` from a thread
// of its own, until destroyed: the writer stays alive while its process runs.
class LivelinessAsserter {
 public:
  LivelinessAsserter(eprosima::fastdds::dds::DataWriter* writer, double period_s)
      : thread_([this, writer, period_s] {
          const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(period_s));
          std::unique_lock<std::mutex> lock(mutex_);
          while (!stop_) {
            writer->assert_liveliness();
            wake_.wait_for(lock, period, [this] { return stop_; });
          }
        }) {}
  ~LivelinessAsserter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LivelinessAsserter(const LivelinessAsserter&) = delete;
  LivelinessAsserter& operator=(const LivelinessAsserter&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

template <typename T, typename PubSubType>
class Writer : public eprosima::fastdds::dds::DataWriterListener {
 public:
  Writer(Node* node, const std::string& topic_name, TopicKind kind) : node_(node) {
    auto* topic = node->TopicFor<PubSubType>(topic_name);
    writer_ = node->publisher()->create_datawriter(topic, MakeWriterQos(kind), this);
    if (writer_ == nullptr) throw DdsError("cannot create a DDS writer on " + topic_name);
    if (kind == TopicKind::kCommand) {
      asserter_ = std::make_unique<LivelinessAsserter>(writer_, kCommandLivelinessAssertS);
    }
  }
  ~Writer() override {
    asserter_.reset();
    if (writer_ != nullptr) node_->publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns false when the sample could not be queued (never throws).
  bool Write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  const MatchCounter& matched() const { return matched_; }
  eprosima::fastdds::dds::DataWriter* raw() { return writer_; }

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.set(status.current_count);
  }

 private:
  Node* node_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  MatchCounter matched_;
  std::unique_ptr<LivelinessAsserter> asserter_;  // command writers only
};

template <typename T, typename PubSubType>
class Reader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;
  // Called on a DDS thread when a matched writer's liveliness changes
  // (alive_count, not_alive_count).
  using LivelinessCallback = std::function<void(const eprosima::fastdds::dds::LivelinessChangedStatus&)>;

  Reader(Node* node, const std::string& topic_name, TopicKind kind, Callback on_sample,
         LivelinessCallback on_liveliness = nullptr)
      : node_(node), on_sample_(std::move(on_sample)), on_liveliness_(std::move(on_liveliness)) {
    auto* topic = node->TopicFor<PubSubType>(topic_name);
    reader_ = node->subscriber()->create_datareader(topic, MakeReaderQos(kind), this);
    if (reader_ == nullptr) throw DdsError("cannot create a DDS reader on " + topic_name);
  }
  ~Reader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      node_->subscriber()->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const MatchCounter& matched() const { return matched_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCodeOk()) {
      if (info.valid_data && on_sample_) on_sample_(sample_, info);
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.set(status.current_count);
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    if (on_liveliness_) on_liveliness_(status);
  }

 private:
  static eprosima::fastrtps::types::ReturnCode_t ReturnCodeOk() {
    return eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  Node* node_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Callback on_sample_;
  LivelinessCallback on_liveliness_;
  MatchCounter matched_;
  T sample_;  // reused by take_next_sample; touched only by the listener thread
};

}  // namespace coilsim::dds
