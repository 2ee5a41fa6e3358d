#pragma once
// LLRP 1.0.1 (EPCglobal Low Level Reader Protocol), the part a client of a fixed UHF reader
// needs: framing, the messages that set up an inventory and report its tags, and the reader's
// status and events. Big-endian throughout. A message is a 10-byte header (3 reserved bits,
// 3 bits of version = 1, 10 bits of type; 32-bit length including the header; 32-bit id) and
// its parameters: TLV (6 reserved bits, 10-bit type 128..1023, 16-bit length including its
// 4-byte header) or TV (a set top bit, 7-bit type 1..127, a value of the type's fixed size).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters::llrp {

inline constexpr std::uint16_t kDefaultPort = 5084;
inline constexpr std::size_t kHeaderBytes = 10;
/// Longer messages are taken for a broken stream: a report of a few hundred tags is some kB.
inline constexpr std::uint32_t kMaxMessageBytes = 1u << 20;

enum MessageType : std::uint16_t {
  kSetReaderConfig = 3,
  kCloseConnectionResponse = 4,
  kSetReaderConfigResponse = 13,
  kCloseConnection = 14,
  kAddRoSpec = 20,
  kDeleteRoSpec = 21,
  kStartRoSpec = 22,
  kEnableRoSpec = 24,
  kAddRoSpecResponse = 30,
  kDeleteRoSpecResponse = 31,
  kStartRoSpecResponse = 32,
  kEnableRoSpecResponse = 34,
  kRoAccessReport = 61,
  kKeepalive = 62,
  kReaderEventNotification = 63,
  kKeepaliveAck = 72,
  kErrorMessage = 100,
};
/// The message's name in the standard, or "message type N".
std::string messageName(std::uint16_t type);

struct Message {
  std::uint16_t type = 0;
  std::uint32_t id = 0;
  std::vector<std::uint8_t> body;  ///< the parameters, after the header
};

/// Cuts a TCP byte stream into messages. A header that cannot be one (another version, a length
/// under the header's or beyond kMaxMessageBytes) is an error: TCP has no frame marks to find the
/// next message by, so the connection must be opened anew.
class MessageStream {
 public:
  void push(std::span<const std::uint8_t> bytes);
  /// The next whole message, nullopt until more bytes come, or why the stream is broken.
  navigation::Result<std::optional<Message>> next();
  void reset();
  /// Bytes taken so far: where in the stream a broken header was.
  std::uint64_t offset() const { return consumed_; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  std::uint64_t consumed_ = 0;
};

std::vector<std::uint8_t> encode(const Message& message);

/// One TagReportData of a report: the EPC and what the reader's report selector asked for.
struct TagReport {
  std::string epc;                                 ///< hexadecimal, upper case, 2 digits a byte
  std::optional<std::uint16_t> antenna;            ///< AntennaID
  std::optional<std::int8_t> peak_rssi_dbm;        ///< PeakRSSI
  std::optional<std::uint64_t> first_seen_utc_us;  ///< FirstSeenTimestampUTC
  std::optional<std::uint64_t> last_seen_utc_us;   ///< LastSeenTimestampUTC
};

/// The tags of an RO_ACCESS_REPORT. A TagReportData that cannot be read is left out, its
/// reason (with its byte offset in the message) in `malformed`; a report whose parameters
/// overrun the message is an error.
struct AccessReport {
  std::vector<TagReport> tags;
  std::vector<std::string> malformed;
};
navigation::Result<AccessReport> decodeAccessReport(const Message& message);

/// LLRPStatus: a status code, its description, and the field or parameter it names.
struct Status {
  std::uint16_t code = 0;
  std::string description;
  std::string detail;  ///< "field 2: error 101", "parameter 183: error 203" when given
  bool success() const { return code == 0; }
  /// "M_ParameterError (100): <description>; parameter 183: ..." for messages.
  std::string toString() const;
};
/// The LLRPStatus of a response or an ERROR_MESSAGE.
navigation::Result<Status> decodeStatus(const Message& message);

/// READER_EVENT_NOTIFICATION: its time stamp and the events a client acts on.
struct ReaderEvent {
  std::optional<std::uint64_t> utc_us;              ///< UTCTimestamp
  std::optional<std::uint16_t> connection_attempt;  ///< ConnectionAttemptEvent status; 0 success
  bool connection_closed = false;                   ///< ConnectionCloseEvent
  std::vector<std::string> others;                  ///< other events, by name
};
navigation::Result<ReaderEvent> decodeReaderEvent(const Message& message);

/// The client's messages.
Message deleteAllRoSpecs(std::uint32_t id);
/// An ROSpec that starts at once and runs until stopped: one AISpec over all antennas, a C1G2
/// inventory, and a report for every tag read with its antenna, peak RSSI, and first and last
/// seen times (UTC: a reader that keeps only its uptime cannot be mapped to sensor time).
Message addRoSpec(std::uint32_t id, std::uint32_t rospec_id);
Message enableRoSpec(std::uint32_t id, std::uint32_t rospec_id);
Message startRoSpec(std::uint32_t id, std::uint32_t rospec_id);
/// SET_READER_CONFIG asking for a KEEPALIVE every `period_ms`, so that a dead link shows.
Message setKeepalive(std::uint32_t id, std::uint32_t period_ms);
Message keepaliveAck(std::uint32_t id);
Message closeConnection(std::uint32_t id);

}  // namespace monorail::adapters::llrp
