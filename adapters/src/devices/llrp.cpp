#include "monorail/adapters/devices/llrp.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <iterator>

namespace monorail::adapters::llrp {
namespace {

constexpr std::uint8_t kVersion = 1;  // LLRP 1.0.1

// Parameter types (LLRP 1.0.1, section 16).
enum ParameterType : std::uint16_t {
  kTvAntennaId = 1,
  kTvFirstSeenUtc = 2,
  kTvLastSeenUtc = 4,
  kTvPeakRssi = 6,
  kTvEpc96 = 13,
  kUtcTimestamp = 128,
  kRoSpec = 177,
  kRoBoundarySpec = 178,
  kRoSpecStartTrigger = 179,
  kRoSpecStopTrigger = 182,
  kAiSpec = 183,
  kAiSpecStopTrigger = 184,
  kInventoryParameterSpec = 186,
  kKeepaliveSpec = 220,
  kRoReportSpec = 237,
  kTagReportContentSelector = 238,
  kTagReportData = 240,
  kEpcData = 241,
  kReaderEventNotificationData = 246,
  kConnectionAttemptEvent = 256,
  kConnectionCloseEvent = 257,
  kLlrpStatus = 287,
  kFieldError = 288,
  kParameterError = 289,
};

/// The value sizes of the TV parameters (a TV parameter has no length of its own, so one of an
/// unknown type cannot be stepped over).
std::optional<std::size_t> tvSize(std::uint8_t type) {
  // 1 AntennaID .. 16 AccessSpecID, 17 OpSpecID, 18 C1G2SingulationDetails.
  static constexpr std::array<std::uint8_t, 19> kSizes{0, 2, 8, 8,  8, 8, 1, 2, 2, 4,
                                                       2, 2, 2, 12, 2, 2, 4, 2, 4};
  if (type == 0 || type >= kSizes.size()) return std::nullopt;
  return kSizes[type];
}

std::string eventName(std::uint16_t type) {
  switch (type) {
    case 247:
      return "HoppingEvent";
    case 248:
      return "GPIEvent";
    case 249:
      return "ROSpecEvent";
    case 250:
      return "ReportBufferLevelWarningEvent";
    case 251:
      return "ReportBufferOverflowErrorEvent";
    case 252:
      return "ReaderExceptionEvent";
    case 253:
      return "RFSurveyEvent";
    case 254:
      return "AISpecEvent";
    case 255:
      return "AntennaEvent";
    default:
      return "parameter " + std::to_string(type);
  }
}

std::string statusName(std::uint16_t code) {
  switch (code) {
    case 0:
      return "M_Success";
    case 100:
      return "M_ParameterError";
    case 101:
      return "M_FieldError";
    case 102:
      return "M_UnexpectedParameter";
    case 103:
      return "M_MissingParameter";
    case 104:
      return "M_DuplicateParameter";
    case 105:
      return "M_OverflowParameter";
    case 106:
      return "M_OverflowField";
    case 107:
      return "M_UnknownParameter";
    case 108:
      return "M_UnknownField";
    case 109:
      return "M_UnsupportedMessage";
    case 110:
      return "M_UnsupportedVersion";
    case 111:
      return "M_UnsupportedParameter";
    case 200:
      return "P_ParameterError";
    case 201:
      return "P_FieldError";
    case 202:
      return "P_UnexpectedParameter";
    case 203:
      return "P_MissingParameter";
    case 204:
      return "P_DuplicateParameter";
    case 205:
      return "P_OverflowParameter";
    case 206:
      return "P_OverflowField";
    case 207:
      return "P_UnknownParameter";
    case 208:
      return "P_UnknownField";
    case 209:
      return "P_UnsupportedParameter";
    case 300:
      return "A_Invalid";
    case 301:
      return "A_OutOfRange";
    case 401:
      return "R_DeviceError";
    default:
      return "status " + std::to_string(code);
  }
}

/// Big-endian reads within a span, offsets counted from the message's first byte for errors.
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> bytes, std::size_t base) : bytes_(bytes), base_(base) {}
  bool done() const { return at_ >= bytes_.size(); }
  std::size_t left() const { return bytes_.size() - at_; }
  std::size_t offset() const { return base_ + at_; }
  std::uint64_t unsignedOf(std::size_t size) {
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < size; ++i) value = value << 8 | bytes_[at_ + i];
    at_ += size;
    return value;
  }
  std::span<const std::uint8_t> take(std::size_t size) {
    const auto taken = bytes_.subspan(at_, size);
    at_ += size;
    return taken;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t base_;
  std::size_t at_ = 0;
};

struct Parameter {
  std::uint16_t type = 0;
  bool tv = false;
  std::span<const std::uint8_t> value;
  std::size_t value_offset = 0;  ///< in the message
};

navigation::Error overrun(const std::string& what, std::size_t offset) {
  return navigation::Error{what + " at byte " + std::to_string(offset) + " overruns its parent"};
}

/// The parameter at the cursor, its value and where it is.
navigation::Result<Parameter> nextParameter(Cursor& cursor) {
  const std::size_t offset = cursor.offset();
  if (cursor.left() < 1) return overrun("a parameter", offset);
  Parameter parameter;
  const std::uint8_t first = static_cast<std::uint8_t>(cursor.unsignedOf(1));
  if ((first & 0x80) != 0) {
    parameter.tv = true;
    parameter.type = first & 0x7F;
    const auto size = tvSize(static_cast<std::uint8_t>(parameter.type));
    if (!size) {
      return navigation::Error{"TV parameter of unknown type " + std::to_string(parameter.type) +
                               " at byte " + std::to_string(offset)};
    }
    if (cursor.left() < *size)
      return overrun("TV parameter " + std::to_string(parameter.type), offset);
    parameter.value_offset = cursor.offset();
    parameter.value = cursor.take(*size);
    return parameter;
  }
  if (cursor.left() < 3) return overrun("a TLV parameter's header", offset);
  parameter.type = static_cast<std::uint16_t>((first << 8 | cursor.unsignedOf(1)) & 0x03FF);
  const std::size_t length = cursor.unsignedOf(2);
  if (length < 4 || length - 4 > cursor.left()) {
    return navigation::Error{"TLV parameter " + std::to_string(parameter.type) + " at byte " +
                             std::to_string(offset) + " has length " + std::to_string(length) +
                             " with " + std::to_string(cursor.left() + 4) + " bytes left"};
  }
  parameter.value_offset = cursor.offset();
  parameter.value = cursor.take(length - 4);
  return parameter;
}

std::string hexOf(std::span<const std::uint8_t> bytes) {
  std::string hex;
  char digits[3];
  for (const std::uint8_t byte : bytes) {
    std::snprintf(digits, sizeof digits, "%02X", byte);
    hex += digits;
  }
  return hex;
}

navigation::Result<TagReport> decodeTagReport(const Parameter& data) {
  TagReport tag;
  Cursor cursor(data.value, data.value_offset);
  while (!cursor.done()) {
    auto parameter = nextParameter(cursor);
    if (!parameter) return parameter.error();
    const Parameter& p = parameter.value();
    Cursor value(p.value, p.value_offset);
    if (p.tv) {
      switch (p.type) {
        case kTvEpc96:
          tag.epc = hexOf(p.value);
          break;
        case kTvAntennaId:
          tag.antenna = static_cast<std::uint16_t>(value.unsignedOf(2));
          break;
        case kTvPeakRssi:
          tag.peak_rssi_dbm = static_cast<std::int8_t>(value.unsignedOf(1));
          break;
        case kTvFirstSeenUtc:
          tag.first_seen_utc_us = value.unsignedOf(8);
          break;
        case kTvLastSeenUtc:
          tag.last_seen_utc_us = value.unsignedOf(8);
          break;
        default:
          break;  // ROSpecID, SpecIndex, ChannelIndex, ...: not needed
      }
    } else if (p.type == kEpcData) {
      if (p.value.size() < 2) return overrun("EPCData", p.value_offset);
      const std::size_t bits = value.unsignedOf(2);
      if ((bits + 7) / 8 > value.left()) {
        return navigation::Error{"EPCData at byte " + std::to_string(p.value_offset) + " claims " +
                                 std::to_string(bits) + " bits in " + std::to_string(value.left()) +
                                 " bytes"};
      }
      tag.epc = hexOf(value.take((bits + 7) / 8));
    }
  }
  if (tag.epc.empty()) {
    return navigation::Error{"TagReportData at byte " + std::to_string(data.value_offset - 4) +
                             " has no EPC"};
  }
  return tag;
}

navigation::Result<Status> decodeLlrpStatus(const Parameter& status_parameter) {
  Status status;
  Cursor cursor(status_parameter.value, status_parameter.value_offset);
  if (cursor.left() < 4) return overrun("LLRPStatus", status_parameter.value_offset);
  status.code = static_cast<std::uint16_t>(cursor.unsignedOf(2));
  const std::size_t characters = cursor.unsignedOf(2);
  if (characters > cursor.left()) return overrun("LLRPStatus's description", cursor.offset());
  const auto text = cursor.take(characters);
  status.description.assign(text.begin(), text.end());
  while (!cursor.done()) {
    auto parameter = nextParameter(cursor);
    if (!parameter) return parameter.error();
    Cursor value(parameter.value().value, parameter.value().value_offset);
    if (value.left() < 4) continue;
    const std::uint64_t what = value.unsignedOf(2);
    const std::uint64_t code = value.unsignedOf(2);
    if (parameter.value().type == kFieldError) {
      status.detail = "field " + std::to_string(what) + ": " + statusName(code);
    } else if (parameter.value().type == kParameterError) {
      status.detail = "parameter " + std::to_string(what) + ": " + statusName(code);
    }
  }
  return status;
}

/// The top-level parameter of `type` in a message, or an error naming the message.
navigation::Result<Parameter> findParameter(const Message& message, std::uint16_t type,
                                            const char* name) {
  Cursor cursor(message.body, kHeaderBytes);
  while (!cursor.done()) {
    auto parameter = nextParameter(cursor);
    if (!parameter) return parameter.error();
    if (!parameter.value().tv && parameter.value().type == type) return parameter.value();
  }
  return navigation::Error{messageName(message.type) + " without " + name};
}

void put(std::vector<std::uint8_t>& out, std::uint64_t value, std::size_t size) {
  for (std::size_t i = size; i-- > 0;) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

/// A TLV parameter around `value`.
std::vector<std::uint8_t> tlv(std::uint16_t type, const std::vector<std::uint8_t>& value) {
  std::vector<std::uint8_t> out;
  out.reserve(value.size() + 4);
  put(out, type, 2);
  put(out, value.size() + 4, 2);
  std::copy(value.begin(), value.end(), std::back_inserter(out));
  return out;
}

std::vector<std::uint8_t> operator+(std::vector<std::uint8_t> a,
                                    const std::vector<std::uint8_t>& b) {
  std::copy(b.begin(), b.end(), std::back_inserter(a));
  return a;
}

std::vector<std::uint8_t> fields(
    std::initializer_list<std::pair<std::uint64_t, std::size_t>> values) {
  std::vector<std::uint8_t> out;
  for (const auto& [value, size] : values) put(out, value, size);
  return out;
}

Message withRoSpecId(std::uint16_t type, std::uint32_t id, std::uint32_t rospec_id) {
  return {type, id, fields({{rospec_id, 4}})};
}

}  // namespace

std::string messageName(std::uint16_t type) {
  switch (type) {
    case kSetReaderConfig:
      return "SET_READER_CONFIG";
    case kCloseConnectionResponse:
      return "CLOSE_CONNECTION_RESPONSE";
    case kSetReaderConfigResponse:
      return "SET_READER_CONFIG_RESPONSE";
    case kCloseConnection:
      return "CLOSE_CONNECTION";
    case kAddRoSpec:
      return "ADD_ROSPEC";
    case kDeleteRoSpec:
      return "DELETE_ROSPEC";
    case kStartRoSpec:
      return "START_ROSPEC";
    case kEnableRoSpec:
      return "ENABLE_ROSPEC";
    case kAddRoSpecResponse:
      return "ADD_ROSPEC_RESPONSE";
    case kDeleteRoSpecResponse:
      return "DELETE_ROSPEC_RESPONSE";
    case kStartRoSpecResponse:
      return "START_ROSPEC_RESPONSE";
    case kEnableRoSpecResponse:
      return "ENABLE_ROSPEC_RESPONSE";
    case kRoAccessReport:
      return "RO_ACCESS_REPORT";
    case kKeepalive:
      return "KEEPALIVE";
    case kReaderEventNotification:
      return "READER_EVENT_NOTIFICATION";
    case kKeepaliveAck:
      return "KEEPALIVE_ACK";
    case kErrorMessage:
      return "ERROR_MESSAGE";
    default:
      return "message type " + std::to_string(type);
  }
}

void MessageStream::push(std::span<const std::uint8_t> bytes) {
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void MessageStream::reset() {
  buffer_.clear();
  start_ = 0;
  consumed_ = 0;
}

navigation::Result<std::optional<Message>> MessageStream::next() {
  const std::size_t available = buffer_.size() - start_;
  if (available < kHeaderBytes) return std::optional<Message>{};
  Cursor header(std::span<const std::uint8_t>(buffer_).subspan(start_, kHeaderBytes), 0);
  const auto type_and_version = static_cast<std::uint16_t>(header.unsignedOf(2));
  const auto length = static_cast<std::uint32_t>(header.unsignedOf(4));
  const auto id = static_cast<std::uint32_t>(header.unsignedOf(4));
  const std::string at = " at stream byte " + std::to_string(consumed_);
  if ((type_and_version >> 10 & 0x7) != kVersion) {
    return navigation::Error{"a message of LLRP version " +
                             std::to_string(type_and_version >> 10 & 0x7) + at +
                             ", not 1 (1.0.1): the stream is broken"};
  }
  const std::uint16_t type = type_and_version & 0x03FF;
  if (length < kHeaderBytes || length > kMaxMessageBytes) {
    return navigation::Error{messageName(type) + at + " claims " + std::to_string(length) +
                             " bytes, outside 10 to " + std::to_string(kMaxMessageBytes) +
                             ": the stream is broken"};
  }
  if (available < length) return std::optional<Message>{};
  Message message{type, id, {}};
  const auto body = buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + kHeaderBytes);
  message.body.assign(body, body + static_cast<std::ptrdiff_t>(length - kHeaderBytes));
  start_ += length;
  consumed_ += length;
  // Compacted once most of the buffer is behind: a long report stream copies little.
  if (start_ > buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  return std::optional<Message>{std::move(message)};
}

std::vector<std::uint8_t> encode(const Message& message) {
  std::vector<std::uint8_t> out;
  put(out, std::uint64_t{kVersion} << 10 | message.type, 2);
  put(out, message.body.size() + kHeaderBytes, 4);
  put(out, message.id, 4);
  out.insert(out.end(), message.body.begin(), message.body.end());
  return out;
}

navigation::Result<AccessReport> decodeAccessReport(const Message& message) {
  AccessReport report;
  Cursor cursor(message.body, kHeaderBytes);
  while (!cursor.done()) {
    auto parameter = nextParameter(cursor);
    if (!parameter) return navigation::Error{"RO_ACCESS_REPORT: " + parameter.error().message};
    if (parameter.value().tv || parameter.value().type != kTagReportData) continue;
    auto tag = decodeTagReport(parameter.value());
    if (tag) {
      report.tags.push_back(std::move(tag).value());
    } else {
      report.malformed.push_back(tag.error().message);
    }
  }
  return report;
}

std::string Status::toString() const {
  std::string text = statusName(code) + " (" + std::to_string(code) + ")";
  if (!description.empty()) text += ": " + description;
  if (!detail.empty()) text += "; " + detail;
  return text;
}

navigation::Result<Status> decodeStatus(const Message& message) {
  auto parameter = findParameter(message, kLlrpStatus, "LLRPStatus");
  if (!parameter) return parameter.error();
  auto status = decodeLlrpStatus(parameter.value());
  if (!status) return navigation::Error{messageName(message.type) + ": " + status.error().message};
  return status;
}

navigation::Result<ReaderEvent> decodeReaderEvent(const Message& message) {
  auto data = findParameter(message, kReaderEventNotificationData, "ReaderEventNotificationData");
  if (!data) return data.error();
  ReaderEvent event;
  Cursor cursor(data.value().value, data.value().value_offset);
  while (!cursor.done()) {
    auto parameter = nextParameter(cursor);
    if (!parameter)
      return navigation::Error{messageName(message.type) + ": " + parameter.error().message};
    const Parameter& p = parameter.value();
    Cursor value(p.value, p.value_offset);
    if (p.type == kUtcTimestamp && value.left() >= 8) {
      event.utc_us = value.unsignedOf(8);
    } else if (p.type == kConnectionAttemptEvent && value.left() >= 2) {
      event.connection_attempt = static_cast<std::uint16_t>(value.unsignedOf(2));
    } else if (p.type == kConnectionCloseEvent) {
      event.connection_closed = true;
    } else if (p.type != kUtcTimestamp) {
      event.others.push_back(eventName(p.type));
    }
  }
  return event;
}

Message deleteAllRoSpecs(std::uint32_t id) {
  return withRoSpecId(kDeleteRoSpec, id, 0);
}

Message addRoSpec(std::uint32_t id, std::uint32_t rospec_id) {
  constexpr std::uint8_t kImmediate = 1, kNullTrigger = 0, kEpcGlobalClass1Gen2 = 1;
  constexpr std::uint8_t kUponNTagsOrEndOfRoSpec = 2;
  // TagReportContentSelector: AntennaID (bit 12), PeakRSSI (10), FirstSeenTimestamp (9) and
  // LastSeenTimestamp (8) of its 16 bits, counted from the least.
  constexpr std::uint16_t kReportContent = 1u << 12 | 1u << 10 | 1u << 9 | 1u << 8;
  const auto boundary =
      tlv(kRoBoundarySpec, tlv(kRoSpecStartTrigger, fields({{kImmediate, 1}})) +
                               tlv(kRoSpecStopTrigger, fields({{kNullTrigger, 1}, {0, 4}})));
  const auto inventory =
      tlv(kAiSpec, fields({{1, 2}, {0, 2}}) +  // one antenna id: 0, all
                       tlv(kAiSpecStopTrigger, fields({{kNullTrigger, 1}, {0, 4}})) +
                       tlv(kInventoryParameterSpec, fields({{1, 2}, {kEpcGlobalClass1Gen2, 1}})));
  const auto report =
      tlv(kRoReportSpec, fields({{kUponNTagsOrEndOfRoSpec, 1}, {1, 2}}) +
                             tlv(kTagReportContentSelector, fields({{kReportContent, 2}})));
  // Priority 0, CurrentState Disabled.
  return {kAddRoSpec, id,
          tlv(kRoSpec, fields({{rospec_id, 4}, {0, 1}, {0, 1}}) + boundary + inventory + report)};
}

Message enableRoSpec(std::uint32_t id, std::uint32_t rospec_id) {
  return withRoSpecId(kEnableRoSpec, id, rospec_id);
}
Message startRoSpec(std::uint32_t id, std::uint32_t rospec_id) {
  return withRoSpecId(kStartRoSpec, id, rospec_id);
}
Message setKeepalive(std::uint32_t id, std::uint32_t period_ms) {
  constexpr std::uint8_t kPeriodic = 1;
  // ResetToFactoryDefault off (the top bit of the first byte), then the KeepaliveSpec.
  return {kSetReaderConfig, id,
          fields({{0, 1}}) + tlv(kKeepaliveSpec, fields({{kPeriodic, 1}, {period_ms, 4}}))};
}

Message keepaliveAck(std::uint32_t id) {
  return {kKeepaliveAck, id, {}};
}
Message closeConnection(std::uint32_t id) {
  return {kCloseConnection, id, {}};
}

}  // namespace monorail::adapters::llrp
