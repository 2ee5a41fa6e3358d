#pragma once
// The byte-level pieces of MCAP records, shared by the writer and the reader: opcodes, the
// magic, and little-endian encoding and decoding with bounds checked.
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace monorail::mcap::detail {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Appends little-endian fields to a byte buffer.
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { little(v, 2); }
  void u32(std::uint32_t v) { little(v, 4); }
  void u64(std::uint64_t v) { little(v, 8); }
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void stringMap(const std::map<std::string, std::string>& map) {
    std::vector<std::uint8_t> entries;
    Encoder inner(entries);
    for (const auto& [key, value] : map) {
      inner.string(key);
      inner.string(value);
    }
    u32(static_cast<std::uint32_t>(entries.size()));
    bytes(entries);
  }
  /// Starts a record; returns where its length goes, for endRecord.
  std::size_t beginRecord(Opcode op) {
    u8(op);
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  void endRecord(std::size_t length_at) {
    const std::uint64_t length = out_.size() - length_at - 8;
    for (int i = 0; i < 8; ++i) out_[length_at + i] = static_cast<std::uint8_t>(length >> (8 * i));
  }

 private:
  void little(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

/// Reads little-endian fields from a record's content; any read past its end sets failed().
class Decoder {
 public:
  explicit Decoder(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(little(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(little(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little(4)); }
  std::uint64_t u64() { return little(8); }
  std::string string() {
    const std::uint32_t n = u32();
    if (!take(n)) return {};
    return std::string(reinterpret_cast<const char*>(in_.data() + at_ - n), n);
  }
  std::span<const std::uint8_t> bytes(std::uint64_t n) {
    if (!take(n)) return {};
    return in_.subspan(at_ - n, n);
  }
  std::map<std::string, std::string> stringMap() {
    const std::uint32_t n = u32();
    std::map<std::string, std::string> map;
    if (!take(n)) return map;
    Decoder entries(in_.subspan(at_ - n, n));
    while (!entries.failed() && entries.left() > 0) {
      std::string key = entries.string();
      map[key] = entries.string();
    }
    if (entries.failed()) failed_ = true;
    return map;
  }
  std::span<const std::uint8_t> rest() { return bytes(left()); }
  std::uint64_t left() const { return in_.size() - at_; }
  bool failed() const { return failed_; }

 private:
  bool take(std::uint64_t n) {
    if (failed_ || n > left()) {
      failed_ = true;
      return false;
    }
    at_ += n;
    return true;
  }
  std::uint64_t little(int n) {
    if (!take(static_cast<std::uint64_t>(n))) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[at_ - n + i]) << (8 * i);
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::uint64_t at_ = 0;
  bool failed_ = false;
};

std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> bytes);

}  // namespace monorail::mcap::detail
