#pragma once
// The record layer shared by the MCAP writer and reader (mcap.h): the magic,
// the opcodes, and little-endian serialisation into / bounds-checked reading
// from byte buffers, as the specification's "Serialization" section defines
// them. Internal to client_cli.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace coilsim::cli::mcap_detail {

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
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

inline std::vector<uint8_t> Record(uint8_t op, const std::vector<uint8_t>& content) {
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

}  // namespace coilsim::cli::mcap_detail
