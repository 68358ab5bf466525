#pragma once
// A small MCAP writer and reader (https://mcap.dev/spec, major version 0),
// written from the specification: Debian has no MCAP library. No
// compression. The writer puts Schema, Channel and Message records into
// chunks (1 MiB by default) followed by their Message Index records, and
// ends the file with Data End, a summary section (Schemas, Channels, Chunk
// Indexes, Statistics, grouped by opcode), Summary Offset records and the
// Footer, with every CRC32 filled in. The reader checks both magics, the
// footer, the data-section and chunk CRCs, and reads messages in file order
// (and, with the summary, statistics and chunk indexes). No DDS here.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace coilsim::cli {

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding;
  std::vector<uint8_t> data;
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;      // ns since the Unix epoch
  uint64_t publish_time_ns = 0;  // ns since the Unix epoch
  const uint8_t* data = nullptr;  // valid during the callback only
  size_t size = 0;
};

struct McapStatistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct McapChunkIndex {
  uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  uint64_t chunk_start_offset = 0, chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  bool Open(const std::string& path, const std::string& profile, const std::string& library, std::string* error,
            size_t chunk_size_bytes = 1 << 20);
  // Ids start at 1.
  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  void Write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
             const uint8_t* data, size_t size);
  // Writes the last chunk, the summary and the footer; false when a write failed.
  bool Close(std::string* error);
  const McapStatistics& statistics() const { return stats_; }

 private:
  void FlushChunk();
  void Emit(const std::vector<uint8_t>& bytes);  // to the file, counted in the CRC and offset

  FILE* file_ = nullptr;
  std::string path_;
  bool failed_ = false;
  uint64_t offset_ = 0;   // bytes written so far
  uint32_t data_crc_ = 0; // CRC32 of everything written so far
  size_t chunk_size_ = 1 << 20;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::vector<uint8_t> chunk_;  // records of the open chunk
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // channel -> (log time, offset)
  std::vector<McapChunkIndex> chunk_indexes_;
  McapStatistics stats_;
};

class McapReader {
 public:
  // Reads the whole file; false with a message naming the problem.
  bool Open(const std::string& path, std::string* error);
  // Calls `on_message` for every message in file order (chunks included),
  // after the Schema and Channel records before it were read.
  bool ReadMessages(const std::function<void(const McapMessage&)>& on_message, std::string* error);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  bool has_statistics() const { return has_statistics_; }
  const McapStatistics& statistics() const { return stats_; }
  const std::vector<McapChunkIndex>& chunk_indexes() const { return chunk_indexes_; }

 private:
  bool ReadSummary(std::string* error);
  bool ReadRecords(const uint8_t* begin, const uint8_t* end, bool in_chunk,
                   const std::function<void(const McapMessage&)>& on_message, std::string* error, bool* data_end);

  std::vector<uint8_t> bytes_;
  std::string path_, profile_, library_;
  uint64_t summary_start_ = 0;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  bool has_statistics_ = false;
  McapStatistics stats_;
  std::vector<McapChunkIndex> chunk_indexes_;
};

}  // namespace coilsim::cli
