// MCAP reader (mcap.h).
#include "mcap.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>

#include "mcap_records.h"

namespace coilsim::cli {

using namespace mcap_detail;  // the record layer of this file format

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
