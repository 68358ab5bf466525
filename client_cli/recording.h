#pragma once
// coilsim recordings: the session's DDS topics in an MCAP file (mcap.h), one
// channel per topic, the IDL text as the schema (encoding "omgidl", the
// schema named after the type, e.g. "coilsim::msg::CoilState"), each sample
// CDR-encoded exactly as Fast DDS serialises it (encapsulation header
// included, message encoding "cdr"), log time = arrival at the recorder,
// publish time = the writer's source timestamp (ns since the Unix epoch).
#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace coilsim::cli {

struct RecordedTopic {
  const char* topic;        // DDS topic name, e.g. "coilsim/state"
  const char* short_name;   // "state"
  const char* type_name;    // schema name, e.g. "coilsim::msg::CoilState"
  const char* idl_file;     // the IDL file that defines it, e.g. "coil_state.idl"
};

const std::vector<RecordedTopic>& RecordedTopics();

// The omgidl schema text of a topic: geometry.idl followed by its own IDL
// file without the #include lines, so that the text stands alone.
std::string SchemaText(const RecordedTopic& topic);

// Serialises / deserialises a sample with its Fast DDS type support.
template <typename T, typename PubSubType>
std::vector<uint8_t> ToCdr(const T& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  if (!type.serialize(const_cast<T*>(&sample), &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <typename T, typename PubSubType>
bool FromCdr(const uint8_t* data, size_t size, T* out) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::copy(data, data + size, payload.data);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type.deserialize(&payload, out);
  } catch (...) {
    return false;  // malformed CDR: fastcdr throws on a buffer overrun
  }
}

int RunRecord(const std::vector<std::string>& args);
int RunReplay(const std::vector<std::string>& args);
int RunExport(const std::vector<std::string>& args);

}  // namespace coilsim::cli
