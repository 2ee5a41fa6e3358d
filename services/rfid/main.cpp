// monorail-rfid: RFID acquisition. Publishes the reads of a crane's tag reader as RfidRead,
// numbered. Sources:
//  - `llrp`, a fixed UHF reader speaking LLRP 1.0.1 over TCP ([rfid_reader] in the
//    configuration, --reader HOST[:PORT]): it waits for the reader's connection event, deletes
//    its ROSpecs, asks for a keepalive, adds, enables and starts an inventory that reports every
//    tag read, and answers keepalives. Each read's reader time is mapped to the host's
//    CLOCK_MONOTONIC, the IMU's time base (adapters/devices/reader_clock.hpp); a read that
//    cannot be mapped, a malformed TagReportData and an ERROR_MESSAGE are counted as rejected
//    with the message type and byte offset; a broken stream, a refused setup, a reader silent
//    for three keepalives or a closed connection open it again, backing off up to 10 s.
//  - `csv`, the RFID file format of the tools (t,reader_id,epc,antenna,rssi_dbm), paced at its
//    own time (or --rate times faster), in the file's time.
#include <chrono>
#include <cmath>
#include <thread>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/devices/file_descriptor.hpp"
#include "monorail/adapters/devices/llrp.hpp"
#include "monorail/adapters/devices/reader_clock.hpp"
#include "monorail/adapters/devices/tcp_connection.hpp"
#include "monorail/adapters/rfid_csv.hpp"

namespace monorail {
namespace {

/// [rfid_reader]: the reader on the network.
struct ReaderOptions {
  std::string reader = "192.168.1.50";
  int reader_id = 1;
  double keepalive_s = 5.0;  ///< the reader is asked for a KEEPALIVE this often
  adapters::ReaderClockSettings clock;
};

navigation::Result<ReaderOptions> readReaderOptions(const service::Config& config) {
  service::Section section = config.section("rfid_reader");
  ReaderOptions options;
  options.reader = section.text("reader", options.reader);
  options.reader_id = static_cast<int>(section.integer("reader_id", options.reader_id, 0, 1000));
  options.keepalive_s = section.number("keepalive_s", options.keepalive_s, 0.1, 3600.0);
  options.clock.max_age_s = section.number("max_read_age_s", options.clock.max_age_s, 0.01, 60.0);
  options.clock.jump_s = section.number("clock_jump_s", options.clock.jump_s, 0.001, 3600.0);
  if (auto finished = section.finish(); !finished) return finished.error();
  return options;
}

class ReadPublisher {
 public:
  ReadPublisher(const std::string& crane_id, dds::Participant& participant, service::Status& status)
      : crane_id_(crane_id), writer_(participant, crane_id), status_(status) {}
  void publish(const navigation::RfidRead& read) {
    monorail_RfidRead sample;
    dds::toDds(crane_id_, ++sequence_, read, sample);
    status_.send(writer_, sample);
  }
  void waitForReaders(const dds::WaitSet& stopping) const {
    service::waitForReaders(writer_, stopping);
  }

 private:
  std::string crane_id_;
  dds::Writer<monorail_RfidRead> writer_;
  service::Status& status_;
  std::uint64_t sequence_ = 0;
};

class LlrpAcquisition {
 public:
  LlrpAcquisition(const std::string& crane_id, const ReaderOptions& options, std::string host,
                  std::uint16_t port, dds::Participant& participant)
      : options_(options),
        host_(std::move(host)),
        port_(port),
        clock_(options.clock),
        status_(participant, "monorail-rfid", crane_id),
        publisher_(crane_id, participant, status_) {}

  void run(const dds::WaitSet& stopping) {
    status_.setState(monorail_SERVICE_RUNNING);
    std::vector<std::uint8_t> buffer(65536);
    while (!stopping.stopping()) {
      status_.beat();
      if (!connection_ && !connect(stopping)) continue;
      auto count = connection_->read(buffer, /*timeout_ms=*/100);
      if (!count) {
        drop(count.error().message);
        continue;
      }
      if (count.value() == 0) {
        noticeSilence();
        continue;
      }
      last_message_ = std::chrono::steady_clock::now();
      stream_.push(std::span(buffer).first(count.value()));
      takeMessages(adapters::monotonicNow_ns());
    }
    if (connection_) static_cast<void>(send(adapters::llrp::closeConnection(++message_id_)));
    status_.setState(monorail_SERVICE_STOPPING);
    spdlog::info("{} reads published; {} reports; connected {} times", status_.samples_out,
                 reports_, connections_);
    status_.logTotals();
  }

 private:
  static constexpr std::uint32_t kRoSpecId = 1;

  /// One try, once the back-off since the last failure has passed.
  bool connect(const dds::WaitSet& stopping) {
    service::waitBeating(next_attempt_, stopping, status_);
    if (stopping.stopping()) return false;
    auto connection = adapters::TcpConnection::connect(host_, port_, /*timeout_ms=*/2000);
    if (!connection) {
      if (connection.error().message != last_connect_error_)
        status_.error(connection.error().message);
      last_connect_error_ = connection.error().message;
      backOff();
      return false;
    }
    connection_.emplace(std::move(connection).value());
    last_connect_error_.clear();
    stream_.reset();
    last_message_ = std::chrono::steady_clock::now();
    ++connections_;
    spdlog::info("{}: connected; awaiting the reader's connection event", connection_->peer());
    return true;
  }

  /// The next try waits the back-off, which doubles up to 10 s until an inventory runs.
  void backOff() {
    next_attempt_ = std::chrono::steady_clock::now() + back_off_;
    back_off_ = std::min(back_off_ * 2, std::chrono::milliseconds(10'000));
  }

  void drop(const std::string& why) {
    status_.error(why + ": connecting again");
    connection_.reset();
    backOff();
  }

  /// A reader asked for keepalives that says nothing for three of them is gone.
  void noticeSilence() {
    const auto quiet = std::chrono::steady_clock::now() - last_message_;
    if (quiet > std::chrono::duration<double>(3.0 * options_.keepalive_s) &&
        quiet > std::chrono::seconds(5)) {
      drop(connection_->peer() + ": no message for " +
           std::to_string(std::chrono::duration<double>(quiet).count()) + " s");
    }
  }

  void takeMessages(std::int64_t arrival_ns) {
    while (connection_) {
      auto message = stream_.next();
      if (!message) {
        status_.rejected(connection_->peer() + ": " + message.error().message);
        // Soon again: a broken stream is not an absent reader.
        back_off_ = std::chrono::milliseconds(500);
        drop(connection_->peer() + ": the stream is broken");
        return;
      }
      if (!message.value()) return;
      handle(*message.value(), arrival_ns);
    }
  }

  void handle(const adapters::llrp::Message& message, std::int64_t arrival_ns) {
    namespace llrp = adapters::llrp;
    const std::string where = connection_->peer() + ": " + llrp::messageName(message.type) +
                              " id " + std::to_string(message.id);
    switch (message.type) {
      case llrp::kReaderEventNotification:
        return onEvent(message, where, arrival_ns);
      case llrp::kKeepalive:
        static_cast<void>(send(llrp::keepaliveAck(message.id)));
        return;
      case llrp::kRoAccessReport:
        return onReport(message, where, arrival_ns);
      case llrp::kErrorMessage: {
        const auto status = llrp::decodeStatus(message);
        return status_.rejected(where + ": " +
                                (status ? status.value().toString() : status.error().message));
      }
      case llrp::kDeleteRoSpecResponse:
      case llrp::kSetReaderConfigResponse:
      case llrp::kAddRoSpecResponse:
      case llrp::kEnableRoSpecResponse:
      case llrp::kStartRoSpecResponse:
        return onResponse(message, where);
      default:
        spdlog::debug("{}: not used", where);
    }
  }

  void onEvent(const adapters::llrp::Message& message, const std::string& where,
               std::int64_t arrival_ns) {
    const auto event = adapters::llrp::decodeReaderEvent(message);
    if (!event) return status_.rejected(where + ": " + event.error().message);
    if (event.value().utc_us) observeClock(*event.value().utc_us, arrival_ns);
    for (const std::string& other : event.value().others) spdlog::info("{}: {}", where, other);
    if (event.value().connection_closed) return drop(where + ": the reader closes the connection");
    if (!event.value().connection_attempt) return;
    if (*event.value().connection_attempt != 0) {
      back_off_ = std::chrono::milliseconds(10'000);
      return drop(where + ": the reader refuses the connection (ConnectionAttemptEvent status " +
                  std::to_string(*event.value().connection_attempt) + ": another client holds it)");
    }
    static_cast<void>(send(adapters::llrp::deleteAllRoSpecs(++message_id_)));
  }

  /// Each setup step's answer starts the next; a refusal is named and the connection opened
  /// again, except for START_ROSPEC, whose ROSpec starts at once when enabled anyway.
  void onResponse(const adapters::llrp::Message& message, const std::string& where) {
    namespace llrp = adapters::llrp;
    const auto status = llrp::decodeStatus(message);
    if (!status) return drop(where + ": " + status.error().message);
    if (!status.value().success()) {
      if (message.type == llrp::kStartRoSpecResponse) {
        spdlog::warn("{}: {} (the ROSpec starts when enabled)", where, status.value().toString());
      } else if (message.type != llrp::kDeleteRoSpecResponse) {
        back_off_ = std::chrono::milliseconds(10'000);
        return drop(where + ": refused: " + status.value().toString());
      }
    }
    switch (message.type) {
      case llrp::kDeleteRoSpecResponse:
        static_cast<void>(send(llrp::setKeepalive(
            ++message_id_, static_cast<std::uint32_t>(std::lround(options_.keepalive_s * 1000)))));
        return;
      case llrp::kSetReaderConfigResponse:
        static_cast<void>(send(llrp::addRoSpec(++message_id_, kRoSpecId)));
        return;
      case llrp::kAddRoSpecResponse:
        static_cast<void>(send(llrp::enableRoSpec(++message_id_, kRoSpecId)));
        return;
      case llrp::kEnableRoSpecResponse:
        static_cast<void>(send(llrp::startRoSpec(++message_id_, kRoSpecId)));
        return;
      default:
        back_off_ = std::chrono::milliseconds(500);
        spdlog::info("{}: inventory running", connection_->peer());
    }
  }

  void onReport(const adapters::llrp::Message& message, const std::string& where,
                std::int64_t arrival_ns) {
    ++reports_;
    const auto report = adapters::llrp::decodeAccessReport(message);
    if (!report) return status_.rejected(where + ": " + report.error().message);
    for (const std::string& malformed : report.value().malformed) {
      status_.rejected(where + ": " + malformed);
    }
    // The newest reader time of the report bounds the clock's offset before its reads are
    // mapped by it.
    std::optional<std::uint64_t> newest_us;
    for (const auto& tag : report.value().tags) {
      for (const auto seen : {tag.first_seen_utc_us, tag.last_seen_utc_us}) {
        if (seen && (!newest_us || *seen > *newest_us)) newest_us = seen;
      }
    }
    if (newest_us) observeClock(*newest_us, arrival_ns);
    for (const auto& tag : report.value().tags) publish(tag, where, arrival_ns);
  }

  void publish(const adapters::llrp::TagReport& tag, const std::string& where,
               std::int64_t arrival_ns) {
    ++status_.samples_in;
    const std::string about = where + ": tag " + tag.epc + ": ";
    if (!tag.first_seen_utc_us) return status_.rejected(about + "no FirstSeenTimestampUTC");
    if (!tag.peak_rssi_dbm) return status_.rejected(about + "no PeakRSSI");
    const auto t_ns = clock_.toHost(*tag.first_seen_utc_us, arrival_ns);
    if (!t_ns) return status_.rejected(about + t_ns.error().message);
    publisher_.publish({t_ns.value(), options_.reader_id, tag.epc, tag.antenna.value_or(0),
                        static_cast<double>(*tag.peak_rssi_dbm)});
  }

  void observeClock(std::uint64_t reader_utc_us, std::int64_t arrival_ns) {
    const auto step_s = clock_.observe(reader_utc_us, arrival_ns);
    if (!step_s) return status_.error(connection_->peer() + ": " + step_s.error().message);
    if (step_s.value()) {
      status_.error(connection_->peer() + ": the reader's clock stepped by " +
                    std::to_string(*step_s.value()) + " s: its offset is learnt anew");
    }
  }

  bool send(const adapters::llrp::Message& message) {
    const auto sent = connection_->write(adapters::llrp::encode(message));
    if (!sent) drop(sent.error().message);
    return static_cast<bool>(sent);
  }

  ReaderOptions options_;
  std::string host_;
  std::uint16_t port_;
  adapters::ReaderClock clock_;
  service::Status status_;
  ReadPublisher publisher_;
  std::optional<adapters::TcpConnection> connection_;
  adapters::llrp::MessageStream stream_;
  std::uint32_t message_id_ = 0;
  std::string last_connect_error_;
  std::chrono::milliseconds back_off_{500};
  std::chrono::steady_clock::time_point next_attempt_{};
  std::chrono::steady_clock::time_point last_message_{};
  std::uint64_t reports_ = 0;
  int connections_ = 0;
};

/// The reads of a file, paced at their own time.
void publishFile(adapters::RfidCsvReader reader, double rate, const dds::WaitSet& stopping,
                 service::Status& status, ReadPublisher& publisher) {
  status.setState(monorail_SERVICE_RUNNING);
  publisher.waitForReaders(stopping);
  const auto start = std::chrono::steady_clock::now();
  std::optional<std::int64_t> first_ns;
  while (!stopping.stopping()) {
    auto read = reader.next();
    if (!read) {
      status.rejected(read.error().message);
      continue;
    }
    if (!read.value()) break;
    ++status.samples_in;
    if (!first_ns) first_ns = read.value()->t_ns;
    const double due_s = navigation::secondsFromNanoseconds(read.value()->t_ns - *first_ns) / rate;
    std::this_thread::sleep_until(start + std::chrono::duration<double>(due_s));
    publisher.publish(*read.value());
    status.beat();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  status.setState(monorail_SERVICE_STOPPING);
  status.logTotals();
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-rfid", "RFID acquisition of one crane");
  std::string source = "llrp";
  std::string file;
  std::string reader;
  double rate = 1.0;
  CLI::App& app = startup.app();
  app.add_option("--source", source, "where the reads come from: llrp or csv")
      ->check(CLI::IsMember({"llrp", "csv"}));
  app.add_option("--reader", reader, "with llrp: HOST[:PORT] (else [rfid_reader].reader)");
  app.add_option("--file", file, "with csv: the RFID file");
  app.add_option("--rate", rate, "with csv: sensor seconds per second")
      ->check(CLI::Range(0.01, 1000.0));
  if (!startup.start(argc, argv)) return startup.exitCode();
  if (source == "csv") {
    if (file.empty()) return startup.fail("--source csv needs --file");
    auto reads = adapters::RfidCsvReader::open(file);
    if (!reads) return startup.fail(reads.error().message);
    startup.announce();
    return startup.run([&](dds::Participant& participant) {
      dds::WaitSet waitset(participant);
      startup.signals().notify(waitset);
      service::Status status(participant, "monorail-rfid", startup.settings().crane_id);
      ReadPublisher publisher(startup.settings().crane_id, participant, status);
      publishFile(std::move(reads).value(), rate, waitset, status, publisher);
    });
  }
  auto options = readReaderOptions(startup.config());
  if (!options) return startup.fail(options.error().message);
  if (!reader.empty()) options.value().reader = reader;
  const auto address = adapters::hostAndPort(options.value().reader, adapters::llrp::kDefaultPort);
  if (!address) return startup.fail("rfid_reader.reader: " + address.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    dds::WaitSet waitset(participant);
    startup.signals().notify(waitset);
    LlrpAcquisition acquisition(startup.settings().crane_id, options.value(), address.value().first,
                                address.value().second, participant);
    acquisition.run(waitset);
  });
}
