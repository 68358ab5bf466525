#include "mcap.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>

namespace coilsim::cli {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian serialisation into a byte vector.
class Out {
 public:
  explicit Out(std::vector<uint8_t>* bytes) : b_(bytes) {}
  void U8(uint8_t v) { b_->push_back(v); }
  void U16(uint16_t v) { Le(v, 2); }
  void U32(uint32_t v) { Le(v, 4); }
  void U64(uint64_t v) { Le(v, 8); }
  void Raw(const uint8_t* p, size_t n) { b_->insert(b_->end(), p, p + n); }
  void Str(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    Raw(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  }
  void StrMap(const std::map<std::string, std::string>& m) {
    std::vector<uint8_t> inner;
    Out o(&inner);
    for (const auto& [k, v] : m) {
      o.Str(k);
      o.Str(v);
    }
    U32(static_cast<uint32_t>(inner.size()));
    Raw(inner.data(), inner.size());
  }
  void U16U64Map(const std::map<uint16_t, uint64_t>& m) {
    U32(static_cast<uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) {
      U16(k);
      U64(v);
    }
  }

 private:
  void Le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>* b_;
};

std::vector<uint8_t> Record(uint8_t op, const std::vector<uint8_t>& content) {
  std::vector<uint8_t> r;
  r.reserve(content.size() + 9);
  Out o(&r);
  o.U8(op);
  o.U64(content.size());
  o.Raw(content.data(), content.size());
  return r;
}

// Bounds-checked little-endian reading; any overrun sets ok() to false.
class In {
 public:
  In(const uint8_t* begin, const uint8_t* end) : p_(begin), end_(end) {}
  bool ok() const { return ok_; }
  size_t left() const { return static_cast<size_t>(end_ - p_); }
  const uint8_t* here() const { return p_; }
  uint8_t U8() { return static_cast<uint8_t>(Le(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Le(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Le(4)); }
  uint64_t U64() { return Le(8); }
  std::string Str() {
    const uint32_t n = U32();
    if (!Need(n)) return {};
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  std::vector<uint8_t> Bytes32() {
    const uint32_t n = U32();
    if (!Need(n)) return {};
    std::vector<uint8_t> v(p_, p_ + n);
    p_ += n;
    return v;
  }
  std::map<std::string, std::string> StrMap() {
    std::map<std::string, std::string> m;
    const uint32_t n = U32();
    if (!Need(n)) return m;
    In inner(p_, p_ + n);
    while (inner.ok() && inner.left() > 0) {
      std::string k = inner.Str();
      std::string v = inner.Str();
      m[k] = v;
    }
    ok_ = ok_ && inner.ok();
    p_ += n;
    return m;
  }
  std::map<uint16_t, uint64_t> U16U64Map() {
    std::map<uint16_t, uint64_t> m;
    const uint32_t n = U32();
    if (!Need(n) || n % 10 != 0) {
      ok_ = false;
      return m;
    }
    for (uint32_t i = 0; i < n / 10; ++i) {
      const uint16_t k = U16();
      m[k] = U64();
    }
    return m;
  }
  bool Skip(uint64_t n) {
    if (!Need(n)) return false;
    p_ += n;
    return true;
  }

 private:
  bool Need(uint64_t n) {
    if (!ok_ || n > left()) ok_ = false;
    return ok_;
  }
  uint64_t Le(int n) {
    if (!Need(static_cast<uint64_t>(n))) return 0;
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p_[i]) << (8 * i);
    p_ += n;
    return v;
  }
  const uint8_t* p_;
  const uint8_t* end_;
  bool ok_ = true;
};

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

// ------------------------------------------------------------------ reader

namespace {

void ReadSchema(In* r, std::map<uint16_t, McapSchema>* out) {
  McapSchema s;
  s.id = r->U16();
  s.name = r->Str();
  s.encoding = r->Str();
  s.data = r->Bytes32();
  if (r->ok()) (*out)[s.id] = std::move(s);
}

void ReadChannel(In* r, std::map<uint16_t, McapChannel>* out) {
  McapChannel ch;
  ch.id = r->U16();
  ch.schema_id = r->U16();
  ch.topic = r->Str();
  ch.message_encoding = r->Str();
  ch.metadata = r->StrMap();
  if (r->ok()) (*out)[ch.id] = std::move(ch);
}

}  // namespace

bool McapReader::Open(const std::string& path, std::string* error) {
  path_ = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  const size_t n = bytes_.size();
  constexpr size_t kFooterRecord = 1 + 8 + 20;
  if (n < 8 + 9 + kFooterRecord + 8 || std::memcmp(bytes_.data(), kMagic, 8) != 0) {
    *error = path + ": not an MCAP file (no leading magic)";
    return false;
  }
  if (std::memcmp(bytes_.data() + n - 8, kMagic, 8) != 0) {
    *error = path + ": the file is truncated (no trailing magic: was the recording interrupted?)";
    return false;
  }
  In footer(bytes_.data() + n - 8 - kFooterRecord, bytes_.data() + n - 8);
  if (footer.U8() != kFooter || footer.U64() != 20) {
    *error = path + ": no footer record before the trailing magic";
    return false;
  }
  summary_start_ = footer.U64();
  const uint64_t summary_offset_start = footer.U64();
  const uint32_t summary_crc = footer.U32();
  const size_t footer_pos = n - 8 - kFooterRecord;
  if (summary_start_ > footer_pos || summary_offset_start > footer_pos) {
    *error = path + ": footer offsets point outside the file";
    return false;
  }
  if (summary_start_ != 0 && summary_crc != 0) {
    const size_t crc_end = footer_pos + 1 + 8 + 16;
    if (Crc32(bytes_.data() + summary_start_, crc_end - summary_start_) != summary_crc) {
      *error = path + ": summary CRC mismatch";
      return false;
    }
  }
  In header(bytes_.data() + 8, bytes_.data() + n);
  if (header.U8() != kHeader) {
    *error = path + ": the first record is not a Header";
    return false;
  }
  const uint64_t length = header.U64();
  In content(header.here(), header.here() + std::min<uint64_t>(length, header.left()));
  profile_ = content.Str();
  library_ = content.Str();
  if (!header.ok() || !content.ok()) {
    *error = path + ": malformed Header record";
    return false;
  }
  return summary_start_ == 0 || ReadSummary(error);
}

bool McapReader::ReadSummary(std::string* error) {
  const size_t footer_pos = bytes_.size() - 8 - 29;
  In in(bytes_.data() + summary_start_, bytes_.data() + footer_pos);
  while (in.ok() && in.left() > 0) {
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (!in.ok() || length > in.left()) break;
    In r(in.here(), in.here() + length);
    if (op == kSchema) {
      ReadSchema(&r, &schemas_);
    } else if (op == kChannel) {
      ReadChannel(&r, &channels_);
    } else if (op == kChunkIndex) {
      McapChunkIndex ci;
      ci.message_start_time_ns = r.U64();
      ci.message_end_time_ns = r.U64();
      ci.chunk_start_offset = r.U64();
      ci.chunk_length = r.U64();
      ci.message_index_offsets = r.U16U64Map();
      ci.message_index_length = r.U64();
      ci.compression = r.Str();
      ci.compressed_size = r.U64();
      ci.uncompressed_size = r.U64();
      if (r.ok()) chunk_indexes_.push_back(ci);
    } else if (op == kStatistics) {
      stats_.message_count = r.U64();
      stats_.schema_count = r.U16();
      stats_.channel_count = r.U32();
      stats_.attachment_count = r.U32();
      stats_.metadata_count = r.U32();
      stats_.chunk_count = r.U32();
      stats_.message_start_time_ns = r.U64();
      stats_.message_end_time_ns = r.U64();
      stats_.channel_message_counts = r.U16U64Map();
      has_statistics_ = r.ok();
    }
    if (!r.ok()) {
      *error = path_ + ": malformed summary record (opcode " + std::to_string(op) + ")";
      return false;
    }
    in.Skip(length);
  }
  if (!in.ok()) {
    *error = path_ + ": malformed summary section";
    return false;
  }
  return true;
}

bool McapReader::ReadRecords(const uint8_t* begin, const uint8_t* end, bool in_chunk,
                             const std::function<void(const McapMessage&)>& on_message, std::string* error,
                             bool* data_end) {
  In in(begin, end);
  while (in.ok() && in.left() > 0) {
    const uint8_t* record_start = in.here();
    const uint8_t op = in.U8();
    const uint64_t length = in.U64();
    if (!in.ok() || length > in.left()) {
      *error = path_ + ": record at byte " + std::to_string(record_start - bytes_.data()) + " overruns the " +
               (in_chunk ? "chunk" : "file");
      return false;
    }
    In r(in.here(), in.here() + length);
    if (op == kSchema) {
      ReadSchema(&r, &schemas_);
    } else if (op == kChannel) {
      ReadChannel(&r, &channels_);
    } else if (op == kMessage) {
      McapMessage m;
      m.channel_id = r.U16();
      m.sequence = r.U32();
      m.log_time_ns = r.U64();
      m.publish_time_ns = r.U64();
      m.data = r.here();
      m.size = r.left();
      if (r.ok()) {
        if (channels_.count(m.channel_id) == 0) {
          *error = path_ + ": a message refers to channel " + std::to_string(m.channel_id) + " before its Channel record";
          return false;
        }
        on_message(m);
      }
    } else if (op == kChunk && !in_chunk) {
      r.U64();
      r.U64();
      const uint64_t uncompressed_size = r.U64();
      const uint32_t crc = r.U32();
      const std::string compression = r.Str();
      const uint64_t size = r.U64();
      if (!r.ok() || size > r.left()) {
        *error = path_ + ": malformed Chunk record";
        return false;
      }
      if (!compression.empty()) {
        *error = path_ + ": chunk compression '" + compression + "' is not supported (only uncompressed chunks)";
        return false;
      }
      if (size != uncompressed_size || (crc != 0 && Crc32(r.here(), size) != crc)) {
        *error = path_ + ": chunk CRC or size mismatch at byte " + std::to_string(record_start - bytes_.data());
        return false;
      }
      if (!ReadRecords(r.here(), r.here() + size, true, on_message, error, data_end)) return false;
    } else if (op == kDataEnd && !in_chunk) {
      const uint32_t crc = r.U32();
      if (r.ok() && crc != 0 && Crc32(bytes_.data(), static_cast<size_t>(record_start - bytes_.data())) != crc) {
        *error = path_ + ": data section CRC mismatch";
        return false;
      }
      *data_end = true;
      return true;
    } else if (op == kFooter && !in_chunk) {
      *data_end = true;  // a file without Data End
      return true;
    }
    if (!r.ok()) {
      *error = path_ + ": malformed record (opcode " + std::to_string(op) + ") at byte " +
               std::to_string(record_start - bytes_.data());
      return false;
    }
    in.Skip(length);
  }
  return true;
}

bool McapReader::ReadMessages(const std::function<void(const McapMessage&)>& on_message, std::string* error) {
  In header(bytes_.data() + 8, bytes_.data() + bytes_.size());
  header.U8();
  const uint64_t length = header.U64();
  const uint8_t* data_begin = header.here() + length;
  const uint8_t* data_end_limit =
      summary_start_ != 0 ? bytes_.data() + summary_start_ : bytes_.data() + bytes_.size() - 8;
  if (data_begin > data_end_limit) {
    *error = path_ + ": malformed Header record";
    return false;
  }
  bool data_end = false;
  return ReadRecords(data_begin, data_end_limit, false, on_message, error, &data_end);
}

}  // namespace coilsim::cli
