// The LLRP reader's edge: framing, the report, status and event decoders against messages built
// byte by byte from LLRP 1.0.1's definitions, the client's messages, the reader clock, and the
// TCP link on loopback.
#include "monorail/adapters/devices/llrp.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <iterator>

#include "monorail/adapters/devices/reader_clock.hpp"
#include "monorail/adapters/devices/tcp_connection.hpp"

namespace monorail::adapters {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put(Bytes& out, std::uint64_t value, std::size_t size) {
  for (std::size_t i = size; i-- > 0;) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
Bytes tlv(std::uint16_t type, const Bytes& value) {
  Bytes out;
  out.reserve(value.size() + 4);
  put(out, type, 2);
  put(out, value.size() + 4, 2);
  std::copy(value.begin(), value.end(), std::back_inserter(out));
  return out;
}
Bytes tv(std::uint8_t type, std::uint64_t value, std::size_t size) {
  Bytes out{static_cast<std::uint8_t>(0x80 | type)};
  put(out, value, size);
  return out;
}
Bytes operator+(Bytes a, const Bytes& b) {
  std::copy(b.begin(), b.end(), std::back_inserter(a));
  return a;
}
Bytes epc96() {
  Bytes out{0x80 | 13};
  for (int i = 0; i < 11; ++i) out.push_back(i == 0 ? 0xE2 : 0x00);
  out.push_back(0x2A);
  return out;
}

TEST(LlrpFraming, EncodesVersionTypeLengthAndId) {
  const Bytes bytes = llrp::encode(llrp::keepaliveAck(0x01020304));
  EXPECT_EQ(bytes, (Bytes{0x04, 72, 0, 0, 0, 10, 1, 2, 3, 4}));  // version 1 in bits 10..12
}

TEST(LlrpFraming, CutsAStreamIntoMessagesWhateverTheReadsSizes) {
  const Bytes first = llrp::encode(llrp::deleteAllRoSpecs(7));
  const Bytes second = llrp::encode(llrp::keepaliveAck(8));
  const Bytes stream = first + second;
  llrp::MessageStream messages;
  messages.push(std::span(stream).first(5));
  ASSERT_TRUE(messages.next());
  EXPECT_FALSE(messages.next().value());  // half a header: wait
  messages.push(std::span(stream).subspan(5, 12));
  const auto deleted = messages.next();
  ASSERT_TRUE(deleted && deleted.value());
  EXPECT_EQ(deleted.value()->type, llrp::kDeleteRoSpec);
  EXPECT_EQ(deleted.value()->id, 7u);
  EXPECT_EQ(deleted.value()->body, (Bytes{0, 0, 0, 0}));
  EXPECT_FALSE(messages.next().value());
  messages.push(std::span(stream).subspan(17));
  const auto ack = messages.next();
  ASSERT_TRUE(ack && ack.value());
  EXPECT_EQ(ack.value()->type, llrp::kKeepaliveAck);
  EXPECT_EQ(messages.offset(), stream.size());
}

TEST(LlrpFraming, ABrokenHeaderIsAnErrorNamingWhereInTheStream) {
  llrp::MessageStream messages;
  messages.push(llrp::encode(llrp::keepaliveAck(1)));
  ASSERT_TRUE(messages.next().value());
  Bytes version2 = llrp::encode(llrp::keepaliveAck(2));
  version2[0] = 0x08;
  messages.push(version2);
  const auto broken = messages.next();
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().message,
            "a message of LLRP version 2 at stream byte 10, not 1 (1.0.1): the stream is broken");
  llrp::MessageStream oversized;
  oversized.push(Bytes{0x04, 61, 0x7F, 0xFF, 0xFF, 0xFF, 0, 0, 0, 1});
  EXPECT_EQ(oversized.next().error().message,
            "RO_ACCESS_REPORT at stream byte 0 claims 2147483647 bytes, outside 10 to 1048576: the "
            "stream is broken");
}

TEST(LlrpReport, ReadsEpcAntennaRssiAndTimesAndLeavesOutWhatIsMalformed) {
  const Bytes full =
      tlv(240, epc96() + tv(1, 2, 2) + tv(6, 0xCE, 1) + tv(2, 1'700'000'000'000'000, 8) +
                   tv(4, 1'700'000'000'000'500, 8) + tv(8, 3, 2) + tv(9, 1, 4));
  const Bytes epc_data = tlv(240, tlv(241, Bytes{0, 16, 0xAB, 0xCD}) + tv(1, 1, 2));
  const Bytes no_epc = tlv(240, tv(1, 1, 2));
  const Bytes unknown_tv = tlv(240, epc96() + tv(100, 0, 0));
  const Bytes short_epc = tlv(240, tlv(241, Bytes{0, 96, 0xAB}));
  const llrp::Message message{llrp::kRoAccessReport, 9,
                              full + epc_data + no_epc + unknown_tv + short_epc};
  const auto report = llrp::decodeAccessReport(message);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report.value().tags.size(), 2u);
  const llrp::TagReport& tag = report.value().tags[0];
  EXPECT_EQ(tag.epc, "E2000000000000000000002A");
  EXPECT_EQ(tag.antenna, 2);
  EXPECT_EQ(tag.peak_rssi_dbm, -50);
  EXPECT_EQ(tag.first_seen_utc_us, 1'700'000'000'000'000u);
  EXPECT_EQ(tag.last_seen_utc_us, 1'700'000'000'000'500u);
  EXPECT_EQ(report.value().tags[1].epc, "ABCD");
  EXPECT_FALSE(report.value().tags[1].peak_rssi_dbm);
  // Offsets count from the message's first byte: the header's 10, then the parameters'.
  const std::size_t no_epc_at = 10 + full.size() + epc_data.size();
  EXPECT_EQ(
      report.value().malformed,
      (std::vector<std::string>{
          "TagReportData at byte " + std::to_string(no_epc_at) + " has no EPC",
          "TV parameter of unknown type 100 at byte " +
              std::to_string(no_epc_at + no_epc.size() + 4 + 13),
          "EPCData at byte " + std::to_string(no_epc_at + no_epc.size() + unknown_tv.size() + 8) +
              " claims 96 bits in 1 bytes"}));
}

TEST(LlrpReport, AParameterOverrunningTheMessageIsAnError) {
  Bytes cut = tlv(240, epc96());
  cut[3] += 10;  // claims 10 bytes more than there are
  const auto report = llrp::decodeAccessReport({llrp::kRoAccessReport, 1, cut});
  ASSERT_FALSE(report);
  EXPECT_EQ(report.error().message,
            "RO_ACCESS_REPORT: TLV parameter 240 at byte 10 has length 27 with 17 bytes left");
}

TEST(LlrpStatus, NamesTheCodeTheDescriptionAndTheFieldInError) {
  const Bytes description{'b', 'a', 'd', ' ', 'I', 'D'};
  Bytes status_value;
  put(status_value, 101, 2);
  put(status_value, description.size(), 2);
  status_value = status_value + description + tlv(288, Bytes{0, 1, 0, 108});
  const auto status = llrp::decodeStatus({llrp::kAddRoSpecResponse, 3, tlv(287, status_value)});
  ASSERT_TRUE(status) << status.error().message;
  EXPECT_FALSE(status.value().success());
  EXPECT_EQ(status.value().toString(), "M_FieldError (101): bad ID; field 1: M_UnknownField");
  const auto missing = llrp::decodeStatus({llrp::kAddRoSpecResponse, 3, {}});
  EXPECT_EQ(missing.error().message, "ADD_ROSPEC_RESPONSE without LLRPStatus");
}

TEST(LlrpEvent, ReadsTheReadersTimeAndTheConnectionAttempt) {
  const Bytes data =
      tlv(128, Bytes{0, 0, 0, 0, 0, 0, 0x10, 0}) + tlv(256, Bytes{0, 0}) + tlv(252, Bytes{0, 0});
  const auto event = llrp::decodeReaderEvent({llrp::kReaderEventNotification, 0, tlv(246, data)});
  ASSERT_TRUE(event) << event.error().message;
  EXPECT_EQ(event.value().utc_us, 0x1000u);
  EXPECT_EQ(event.value().connection_attempt, 0);
  EXPECT_FALSE(event.value().connection_closed);
  EXPECT_EQ(event.value().others, std::vector<std::string>{"ReaderExceptionEvent"});
}

TEST(LlrpClient, AddRoSpecHasTheSizeItsParametersAddUpTo) {
  // ROSpec 4 + 6; ROBoundarySpec 4 + start trigger 5 + stop trigger 9; AISpec 4 + 4 + stop
  // trigger 9 + inventory 7; ROReportSpec 4 + 3 + selector 6: 65, and the header's 10.
  const Bytes bytes = llrp::encode(llrp::addRoSpec(1, 1));
  EXPECT_EQ(bytes.size(), 75u);
  EXPECT_EQ(bytes[11], 177);  // ROSpec: its id, priority and state, then
  EXPECT_EQ(bytes[21], 178);  // ROBoundarySpec, whose first is
  EXPECT_EQ(bytes[25], 179);  // the start trigger:
  EXPECT_EQ(bytes[28], 1);    // Immediate
}

TEST(ReaderClock, TakesTheLeastDelayAndLearnsAStepAnew) {
  ReaderClock clock;
  const std::int64_t offset_ns = 5'000'000'000;  // host minus reader
  // Messages sent at reader time T arrive 0.3 to 2 ms later.
  EXPECT_FALSE(clock.observe(1'000'000, 1'000'000'000 + offset_ns + 2'000'000).value());
  EXPECT_FALSE(clock.observe(2'000'000, 2'000'000'000 + offset_ns + 300'000).value());
  EXPECT_FALSE(clock.observe(3'000'000, 3'000'000'000 + offset_ns + 900'000).value());
  EXPECT_EQ(clock.offset_ns(), offset_ns + 300'000);
  const auto read = clock.toHost(2'500'000, 3'000'000'000 + offset_ns + 900'000);
  ASSERT_TRUE(read);
  EXPECT_EQ(read.value(), 2'500'000'000 + offset_ns + 300'000);
  // The reader's clock set forward 1 s: its times now read 1 s more; taken at once.
  const auto forward = clock.observe(5'000'000, 4'000'000'000 + offset_ns + 400'000).value();
  ASSERT_TRUE(forward);
  EXPECT_NEAR(*forward, 1.0 - 0.0001, 1e-9);
  EXPECT_EQ(clock.offset_ns(), offset_ns - 1'000'000'000 + 400'000);
}

TEST(ReaderClock, TakesAStepBackOnlyWhenThreeMessagesInARowSayIt) {
  ReaderClock clock;
  const std::int64_t offset_ns = 5'000'000'000;
  ASSERT_TRUE(clock.observe(1'000'000, 1'000'000'000 + offset_ns + 300'000));
  // One report 50 ms late (a retransmission): the offset holds, its reads are not mapped.
  EXPECT_FALSE(clock.observe(2'000'000, 2'000'000'000 + offset_ns + 50'000'000).value());
  EXPECT_EQ(clock.offset_ns(), offset_ns + 300'000);
  const auto late = clock.toHost(2'000'000, 2'000'000'000 + offset_ns + 50'000'000);
  ASSERT_FALSE(late);
  EXPECT_EQ(late.error().message,
            "the reader's clock is 49700 us behind its earlier messages: a late message or the "
            "clock set back, not mapped until 3 in a row tell which");
  // The next on time: the late one forgotten, reads mapped again.
  EXPECT_FALSE(clock.observe(3'000'000, 3'000'000'000 + offset_ns + 400'000).value());
  EXPECT_TRUE(clock.toHost(3'000'000, 3'000'000'000 + offset_ns + 400'000));
  // The reader's clock set back 2 s: three messages in a row say so.
  EXPECT_FALSE(clock.observe(2'000'000, 4'000'000'000 + offset_ns + 600'000).value());
  EXPECT_FALSE(clock.observe(2'100'000, 4'100'000'000 + offset_ns + 500'000).value());
  const auto back = clock.observe(2'200'000, 4'200'000'000 + offset_ns + 700'000).value();
  ASSERT_TRUE(back);
  // The step as the least of the three bounds shows it: 2 s, less 0.2 ms more delay.
  EXPECT_NEAR(*back, -2.0002, 1e-9);
  EXPECT_EQ(clock.offset_ns(), offset_ns + 2'000'000'000 + 500'000);
  EXPECT_TRUE(clock.toHost(2'200'000, 4'200'000'000 + offset_ns + 700'000));
}

TEST(ReaderClock, RefusesReadsTooOldOrAfterTheirReport) {
  ReaderClock clock({.max_age_s = 5.0});
  EXPECT_FALSE(clock.toHost(1, 1));
  ASSERT_TRUE(clock.observe(10'000'000, 10'000'000'000));
  EXPECT_EQ(clock.toHost(4'000'000, 10'000'000'000).error().message,
            "read at reader time 4000000 us is 6000 ms old on arrival, beyond 5.000000 s");
  EXPECT_EQ(clock.toHost(10'000'100, 10'000'000'000).error().message,
            "read at reader time 10000100 us maps 100 us after its report arrived: the reader's "
            "clock stepped");
  // A time no clock gives, whose nanoseconds would overflow (found by fuzzing).
  EXPECT_EQ(clock.observe(145'881'568'075'979'328, 10'000'000'000).error().message,
            "reader time 145881568075979328 us is past the year 2200: not a clock's");
  EXPECT_FALSE(clock.toHost(145'881'568'075'979'328, 10'000'000'000));
}

TEST(HostAndPort, TakesNamesAddressesAndPorts) {
  EXPECT_EQ(hostAndPort("reader-1", 5084).value(),
            (std::pair<std::string, std::uint16_t>{"reader-1", 5084}));
  EXPECT_EQ(hostAndPort("127.0.0.1:6000", 5084).value().second, 6000);
  EXPECT_EQ(hostAndPort("[::1]:6001", 5084).value(),
            (std::pair<std::string, std::uint16_t>{"::1", 6001}));
  EXPECT_EQ(hostAndPort("::1", 5084).value().first, "::1");
  EXPECT_EQ(hostAndPort("reader:0", 5084).error().message,
            "'reader:0': port '0' is not 1 to 65535");
  EXPECT_EQ(hostAndPort(":5084", 5084).error().message, "':5084': no host");
}

/// A listening socket on a free loopback port.
struct Listener {
  Listener() {
    descriptor = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(descriptor, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    EXPECT_EQ(listen(descriptor, 1), 0);
    socklen_t size = sizeof address;
    getsockname(descriptor, reinterpret_cast<sockaddr*>(&address), &size);
    port = ntohs(address.sin_port);
  }
  ~Listener() { close(descriptor); }
  int descriptor = -1;
  std::uint16_t port = 0;
};

TEST(TcpConnection, TalksToAPeerOnLoopbackAndNoticesItGoing) {
  Listener listener;
  auto connection = TcpConnection::connect("127.0.0.1", listener.port, 1000);
  ASSERT_TRUE(connection) << connection.error().message;
  const int peer = accept(listener.descriptor, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  const Bytes hello{1, 2, 3};
  ASSERT_TRUE(connection.value().write(hello));
  Bytes got(8);
  ASSERT_EQ(recv(peer, got.data(), got.size(), 0), 3);
  ASSERT_EQ(send(peer, "ok", 2, 0), 2);
  const auto count = connection.value().read(got, 1000);
  ASSERT_TRUE(count);
  EXPECT_EQ(count.value(), 2u);
  EXPECT_EQ(connection.value().read(got, 10).value(), 0u);  // quiet: a time-out
  close(peer);
  const auto closed = connection.value().read(got, 1000);
  ASSERT_FALSE(closed);
  EXPECT_EQ(closed.error().message,
            "127.0.0.1:" + std::to_string(listener.port) + ": the reader closed the connection");
}

TEST(TcpConnection, NamesTheAddressARefusedConnectionWasTo) {
  std::uint16_t port = 0;
  {
    Listener closed_soon;
    port = closed_soon.port;
  }
  const auto refused = TcpConnection::connect("127.0.0.1", port, 1000);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "127.0.0.1:" + std::to_string(port) + ": cannot connect: Connection refused");
}

}  // namespace
}  // namespace monorail::adapters
