// MCAP writer (mcap.h), and the CRC32 that the writer and the reader share.
#include "mcap.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>

#include "mcap_records.h"

namespace coilsim::cli {

using namespace mcap_detail;  // the record layer of this file format

namespace {

const std::array<uint32_t, 256>& CrcTable() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc) {
  const auto& table = CrcTable();
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

// ------------------------------------------------------------------ writer

McapWriter::~McapWriter() {
  if (file_ != nullptr) {
    std::string ignored;
    Close(&ignored);
  }
}

void McapWriter::Emit(const std::vector<uint8_t>& bytes) {
  if (file_ == nullptr) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) failed_ = true;
  data_crc_ = Crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

bool McapWriter::Open(const std::string& path, const std::string& profile, const std::string& library,
                      std::string* error, size_t chunk_size_bytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    *error = "cannot create " + path;
    return false;
  }
  path_ = path;
  chunk_size_ = chunk_size_bytes;
  Emit(std::vector<uint8_t>(std::begin(kMagic), std::end(kMagic)));
  std::vector<uint8_t> header;
  Out o(&header);
  o.Str(profile);
  o.Str(library);
  Emit(Record(kHeader, header));
  return !failed_;
}

namespace {

std::vector<uint8_t> SchemaContent(const McapSchema& s) {
  std::vector<uint8_t> c;
  Out o(&c);
  o.U16(s.id);
  o.Str(s.name);
  o.Str(s.encoding);
  o.U32(static_cast<uint32_t>(s.data.size()));
  o.Raw(s.data.data(), s.data.size());
  return c;
}

std::vector<uint8_t> ChannelContent(const McapChannel& ch) {
  std::vector<uint8_t> c;
  Out o(&c);
  o.U16(ch.id);
  o.U16(ch.schema_id);
  o.Str(ch.topic);
  o.Str(ch.message_encoding);
  o.StrMap(ch.metadata);
  return c;
}

}  // namespace

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  McapSchema s;
  s.id = static_cast<uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  const auto record = Record(kSchema, SchemaContent(s));
  chunk_.insert(chunk_.end(), record.begin(), record.end());
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  McapChannel ch;
  ch.id = static_cast<uint16_t>(channels_.size() + 1);
  ch.schema_id = schema_id;
  ch.topic = topic;
  ch.message_encoding = message_encoding;
  ch.metadata = metadata;
  const auto record = Record(kChannel, ChannelContent(ch));
  chunk_.insert(chunk_.end(), record.begin(), record.end());
  channels_.push_back(std::move(ch));
  return channels_.back().id;
}

void McapWriter::Write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                       const uint8_t* data, size_t size) {
  if (chunk_.size() >= chunk_size_) FlushChunk();
  const uint64_t offset = chunk_.size();
  Out o(&chunk_);
  o.U8(kMessage);
  o.U64(2 + 4 + 8 + 8 + size);
  o.U16(channel_id);
  o.U32(sequence);
  o.U64(log_time_ns);
  o.U64(publish_time_ns);
  o.Raw(data, size);
  chunk_index_[channel_id].emplace_back(log_time_ns, offset);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  chunk_has_messages_ = true;
  if (stats_.message_count == 0 || log_time_ns < stats_.message_start_time_ns) stats_.message_start_time_ns = log_time_ns;
  if (stats_.message_count == 0 || log_time_ns > stats_.message_end_time_ns) stats_.message_end_time_ns = log_time_ns;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
}

void McapWriter::FlushChunk() {
  if (chunk_.empty()) return;
  McapChunkIndex index;
  index.message_start_time_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  index.message_end_time_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  index.compression = "";
  index.compressed_size = chunk_.size();
  index.uncompressed_size = chunk_.size();
  std::vector<uint8_t> content;
  content.reserve(chunk_.size() + 40);
  Out o(&content);
  o.U64(index.message_start_time_ns);
  o.U64(index.message_end_time_ns);
  o.U64(chunk_.size());
  o.U32(Crc32(chunk_.data(), chunk_.size()));
  o.Str("");
  o.U64(chunk_.size());
  o.Raw(chunk_.data(), chunk_.size());
  index.chunk_start_offset = offset_;
  const auto record = Record(kChunk, content);
  Emit(record);
  index.chunk_length = record.size();
  const uint64_t indexes_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<uint8_t> mi;
    Out m(&mi);
    m.U16(channel);
    m.U32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, off] : entries) {
      m.U64(time);
      m.U64(off);
    }
    index.message_index_offsets[channel] = offset_;
    Emit(Record(kMessageIndex, mi));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(index);
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

bool McapWriter::Close(std::string* error) {
  if (file_ == nullptr) return !failed_;
  FlushChunk();
  {
    std::vector<uint8_t> c;
    Out o(&c);
    o.U32(data_crc_);  // CRC of every byte before the Data End record
    Emit(Record(kDataEnd, c));
  }
  const uint64_t summary_start = offset_;
  data_crc_ = 0;  // from here on: the summary CRC
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t op, const std::vector<std::vector<uint8_t>>& contents) {
    if (contents.empty()) return;
    const uint64_t start = offset_;
    for (const auto& c : contents) Emit(Record(op, c));
    groups.push_back({op, start, offset_ - start});
  };
  std::vector<std::vector<uint8_t>> contents;
  for (const auto& s : schemas_) contents.push_back(SchemaContent(s));
  group(kSchema, contents);
  contents.clear();
  for (const auto& ch : channels_) contents.push_back(ChannelContent(ch));
  group(kChannel, contents);
  contents.clear();
  for (const auto& ci : chunk_indexes_) {
    std::vector<uint8_t> c;
    Out o(&c);
    o.U64(ci.message_start_time_ns);
    o.U64(ci.message_end_time_ns);
    o.U64(ci.chunk_start_offset);
    o.U64(ci.chunk_length);
    o.U16U64Map(ci.message_index_offsets);
    o.U64(ci.message_index_length);
    o.Str(ci.compression);
    o.U64(ci.compressed_size);
    o.U64(ci.uncompressed_size);
    contents.push_back(std::move(c));
  }
  group(kChunkIndex, contents);
  contents.clear();
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  {
    std::vector<uint8_t> c;
    Out o(&c);
    o.U64(stats_.message_count);
    o.U16(stats_.schema_count);
    o.U32(stats_.channel_count);
    o.U32(stats_.attachment_count);
    o.U32(stats_.metadata_count);
    o.U32(stats_.chunk_count);
    o.U64(stats_.message_start_time_ns);
    o.U64(stats_.message_end_time_ns);
    o.U16U64Map(stats_.channel_message_counts);
    contents.push_back(std::move(c));
  }
  group(kStatistics, contents);
  const uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    std::vector<uint8_t> c;
    Out o(&c);
    o.U8(g.op);
    o.U64(g.start);
    o.U64(g.length);
    Emit(Record(kSummaryOffset, c));
  }
  {
    std::vector<uint8_t> footer;
    Out o(&footer);
    o.U8(kFooter);
    o.U64(20);
    o.U64(summary_start);
    o.U64(summary_offset_start);
    Emit(footer);
    std::vector<uint8_t> crc;
    Out c(&crc);
    c.U32(data_crc_);
    Emit(crc);
  }
  Emit(std::vector<uint8_t>(std::begin(kMagic), std::end(kMagic)));
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !closed) {
    *error = "writing " + path_ + " failed";
    return false;
  }
  return true;
}


}  // namespace coilsim::cli
