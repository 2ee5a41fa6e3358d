// monorail-imu: IMU acquisition. Reads a source of IMU samples and publishes them as ImuBatch,
// numbered. Sources:
//  - `csv`, the IMU file format of the tools (t,dtheta_x,...,dv_z), paced at the sensor's own
//    time (or --rate times faster); a bad record is counted, reported with its file and line,
//    and skipped;
//  - `serial`, a device on a serial line ([imu_device] in the configuration, --device,
//    --protocol, --baud): frames found by header and checksum, stamped by the device clock
//    (adapters/devices/device_clock.hpp), rotated by the mounting into the body frame. A bad
//    frame is counted as rejected, a counter gap as lost and flagged IMU_STATUS_GAP_BEFORE, a
//    failed built-in test flagged IMU_STATUS_SENSOR_FAULT in a batch of its own; a device that
//    goes away is opened again, backing off up to 2 s between tries.
#include <chrono>
#include <thread>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/devices/file_descriptor.hpp"
#include "monorail/adapters/devices/imu_device.hpp"
#include "monorail/adapters/devices/serial_port.hpp"
#include "monorail/adapters/imu_csv.hpp"

namespace monorail {
namespace {

struct ImuOptions {
  std::string source = "csv";
  std::string file;
  double rate = 1.0;
  int batch = 1;
};

/// [imu_device]: the IMU on its serial line.
struct SerialOptions {
  std::string device = "/dev/ttyS0";
  int baud = 921600;
  double device_latency_s = 0.0;  ///< the device's own delay from sampling to sending, s
  adapters::ImuDeviceSettings imu;
};

navigation::Result<SerialOptions> readSerialOptions(const service::Config& config) {
  service::Section section = config.section("imu_device");
  SerialOptions options;
  options.device = section.text("device", options.device);
  options.imu.protocol = section.text("protocol", options.imu.protocol);
  options.baud = static_cast<int>(section.integer("baud", options.baud, 9600, 921600));
  options.imu.clock.nominal_rate_hz = section.number("rate_hz", 1000.0, 1.0, 10000.0);
  options.imu.clock.rate_tolerance_ppm =
      section.number("rate_tolerance_ppm", options.imu.clock.rate_tolerance_ppm, 0.0, 10000.0);
  options.device_latency_s = section.number("latency_s", 0.0, 0.0, 1.0);
  const std::string output = section.text("output", "increments");
  const service::Section::Matrix3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const service::Section::Matrix3 mounting = section.matrix3("mounting", identity);
  if (auto finished = section.finish(); !finished) return finished.error();
  auto named = adapters::imuOutputNamed(output);
  if (!named) return navigation::Error{"imu_device.output: " + named.error().message};
  options.imu.output = named.value();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) options.imu.C_bi(r, c) = mounting[r][c];
  if (auto rotation = adapters::checkRotation(options.imu.C_bi); !rotation) {
    return navigation::Error{"imu_device.mounting: " + rotation.error().message};
  }
  return options;
}

/// The device as the acquisition models it: its protocol, mounting and clock, with the time a
/// frame takes on the line (ten bits a byte: start, eight data, stop) added to the device's
/// own latency, since a frame is stamped when its last byte arrives.
navigation::Result<adapters::ImuDevice> deviceModel(const SerialOptions& serial) {
  auto decoder = adapters::imuDecoderNamed(serial.imu.protocol);
  if (!decoder) return decoder.error();
  adapters::ImuDeviceSettings imu = serial.imu;
  imu.clock.latency_s = serial.device_latency_s +
                        10.0 * static_cast<double>(decoder.value()->frameBytes()) / serial.baud;
  return adapters::ImuDevice::create(imu);
}

/// Numbered ImuBatch of up to `batch` samples of one kind: a gap before a sample, or a change
/// between healthy and faulty, starts a new batch, so that its flags hold for all of it.
class BatchPublisher {
 public:
  BatchPublisher(const std::string& crane_id, int batch, dds::Participant& participant,
                 service::Status& status)
      : crane_id_(crane_id), batch_size_(batch), writer_(participant, crane_id), status_(status) {}

  void add(const navigation::ImuSample& sample, std::uint32_t flags) {
    const bool kind_changes =
        (flags & monorail_IMU_STATUS_GAP_BEFORE) != 0 ||
        (flags & monorail_IMU_STATUS_SENSOR_FAULT) != (flags_ & monorail_IMU_STATUS_SENSOR_FAULT);
    if (!batch_.empty() && kind_changes) publish();
    if (batch_.empty()) flags_ = flags;
    batch_.push_back(sample);
    if (static_cast<int>(batch_.size()) >= batch_size_) publish();
  }
  void publish() {
    if (batch_.empty()) return;
    monorail_ImuBatch sample;
    dds::toDds(crane_id_, ++sequence_, batch_, flags_, storage_, sample);
    if (const std::string failed = writer_.write(sample); !failed.empty()) {
      status_.lost(batch_.size(), failed);
    } else {
      status_.samples_out += batch_.size();
    }
    batch_.clear();
  }
  std::uint64_t batches() const { return sequence_; }

  void waitForReaders(const dds::WaitSet& stopping) const {
    service::waitForReaders(writer_, stopping);
  }

 private:
  std::string crane_id_;
  int batch_size_;
  dds::Writer<monorail_ImuBatch> writer_;
  service::Status& status_;
  std::vector<navigation::ImuSample> batch_;
  std::uint32_t flags_ = monorail_IMU_STATUS_OK;
  std::vector<monorail_ImuIncrement> storage_;
  std::uint64_t sequence_ = 0;
};

class CsvAcquisition {
 public:
  CsvAcquisition(const std::string& crane_id, const ImuOptions& options,
                 adapters::ImuCsvReader reader, dds::Participant& participant)
      : options_(options),
        reader_(std::move(reader)),
        status_(participant, "monorail-imu", crane_id),
        publisher_(crane_id, options.batch, participant, status_) {}

  /// Publishes the whole source, or until `stopping` says so.
  void run(const dds::WaitSet& stopping) {
    status_.setState(monorail_SERVICE_RUNNING);
    publisher_.waitForReaders(stopping);
    const auto start = std::chrono::steady_clock::now();
    std::optional<std::int64_t> first_ns;
    int bad_in_a_row = 0;
    while (!stopping.stopping()) {
      auto sample = reader_.next();
      if (!sample) {
        status_.rejected(sample.error().message);
        // A file that is all bad (or a device gone mad) is not read on for ever.
        if (++bad_in_a_row >= kMaxBadInARow) {
          status_.error(reader_.where() + ": " + std::to_string(kMaxBadInARow) +
                        " bad records in a row: stopping");
          break;
        }
        continue;
      }
      bad_in_a_row = 0;
      if (!sample.value()) break;  // the end of the file
      ++status_.samples_in;
      const navigation::ImuSample& s = *sample.value();
      if (!first_ns) first_ns = s.t_ns;
      const double due_s = navigation::secondsFromNanoseconds(s.t_ns - *first_ns) / options_.rate;
      std::this_thread::sleep_until(start + std::chrono::duration<double>(due_s));
      publisher_.add(s, monorail_IMU_STATUS_OK);
      status_.beat();
    }
    publisher_.publish();
    // Let the last samples reach the readers before the writer goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    status_.setState(monorail_SERVICE_STOPPING);
    spdlog::info("{} samples published in {} batches, {} bad records skipped", status_.samples_out,
                 publisher_.batches(), status_.samples_rejected);
  }

 private:
  static constexpr int kMaxBadInARow = 1000;
  ImuOptions options_;
  adapters::ImuCsvReader reader_;
  service::Status status_;
  BatchPublisher publisher_;
};

class SerialAcquisition {
 public:
  SerialAcquisition(const std::string& crane_id, const ImuOptions& options,
                    const SerialOptions& serial, adapters::ImuDevice device,
                    dds::Participant& participant)
      : serial_(serial),
        device_(std::move(device)),
        status_(participant, "monorail-imu", crane_id),
        publisher_(crane_id, options.batch, participant, status_) {}

  /// Reads the device until `stopping` says so, opening it again whenever it goes.
  void run(const dds::WaitSet& stopping) {
    status_.setState(monorail_SERVICE_RUNNING);
    std::vector<std::uint8_t> buffer(65536);
    while (!stopping.stopping()) {
      status_.beat();
      if (!port_ && !open(stopping)) continue;
      auto count = port_->read(buffer, /*timeout_ms=*/100);
      if (!count) {
        status_.error(count.error().message + ": opening it again");
        port_.reset();
        backOff(stopping);
        continue;
      }
      if (count.value() == 0) {
        noticeSilence();
        continue;
      }
      const std::int64_t arrival_ns = adapters::monotonicNow_ns();
      last_bytes_ = std::chrono::steady_clock::now();
      back_off_ = std::chrono::milliseconds(100);  // the device answers: it is back
      take(std::span(buffer).first(count.value()), arrival_ns, port_->queuedBytes());
    }
    publisher_.publish();
    status_.setState(monorail_SERVICE_STOPPING);
    const adapters::DecoderCounts& counts = device_.counts();
    spdlog::info(
        "{} samples published in {} batches; {} frames, {} failed their CRC, {} bytes "
        "skipped; the device opened {} times",
        status_.samples_out, publisher_.batches(), counts.frames, counts.bad_checksums,
        counts.skipped_bytes, opened_);
    status_.logTotals();
  }

 private:
  /// One try at opening the device; after a failure, backs off.
  bool open(const dds::WaitSet& stopping) {
    auto port = adapters::SerialPort::open(serial_.device, serial_.baud);
    if (!port) {
      if (port.error().message != last_open_error_) status_.error(port.error().message);
      last_open_error_ = port.error().message;
      backOff(stopping);
      return false;
    }
    port_.emplace(std::move(port).value());
    last_open_error_.clear();
    last_bytes_ = std::chrono::steady_clock::now();
    silent_ = false;
    device_.reopened();
    spdlog::info("{}: open at {} baud, {} at {} Hz", serial_.device, serial_.baud,
                 serial_.imu.protocol, serial_.imu.clock.nominal_rate_hz);
    ++opened_;
    return true;
  }

  /// Waits before the next try, twice as long each time up to 2 s until the device sends
  /// again, so that an absent device, or one that opens and fails at once, costs little and a
  /// returning one is soon read. The heartbeat goes on meanwhile.
  void backOff(const dds::WaitSet& stopping) {
    service::waitBeating(std::chrono::steady_clock::now() + back_off_, stopping, status_);
    back_off_ = std::min(back_off_ * 2, std::chrono::milliseconds(2000));
  }

  /// A device open but quiet for a second is worth a word: a wrong baud rate, a device not
  /// configured to stream, a cable in the wrong port.
  void noticeSilence() {
    if (silent_ || std::chrono::steady_clock::now() - last_bytes_ < std::chrono::seconds(1)) {
      return;
    }
    silent_ = true;
    status_.error(serial_.device + ": no bytes for 1 s");
  }

  void take(std::span<const std::uint8_t> bytes, std::int64_t arrival_ns, std::size_t queued) {
    silent_ = false;
    const adapters::DeviceRead read = device_.take(bytes, arrival_ns, queued);
    for (const std::string& rejected : read.rejected) {
      status_.rejected(serial_.device + ": " + rejected);
    }
    for (const adapters::DeviceSample& sample : read.samples) {
      ++status_.samples_in;
      std::uint32_t flags = monorail_IMU_STATUS_OK;
      if (sample.missed_before > 0) {
        status_.lost(sample.missed_before, serial_.device + ": the sample counter skipped " +
                                               std::to_string(sample.missed_before));
        flags |= monorail_IMU_STATUS_GAP_BEFORE;
      }
      // After the first stream, a new one follows a time the device was away.
      if (sample.new_stream && status_.samples_in > 1) flags |= monorail_IMU_STATUS_GAP_BEFORE;
      if (!sample.healthy) {
        status_.rejected(serial_.device + ": " + sample.fault);
        flags |= monorail_IMU_STATUS_SENSOR_FAULT;
      }
      publisher_.add(sample.sample, flags);
    }
  }

  SerialOptions serial_;
  adapters::ImuDevice device_;
  service::Status status_;
  BatchPublisher publisher_;
  std::optional<adapters::SerialPort> port_;
  std::string last_open_error_;
  std::chrono::milliseconds back_off_{100};
  std::chrono::steady_clock::time_point last_bytes_{};
  bool silent_ = false;
  int opened_ = 0;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-imu", "IMU acquisition of one crane");
  ImuOptions options;
  std::string device;
  std::string protocol;
  int baud = 0;
  CLI::App& app = startup.app();
  app.add_option("--source", options.source, "where the samples come from: csv or serial")
      ->check(CLI::IsMember({"csv", "serial"}));
  app.add_option("--file", options.file, "with csv: the IMU file");
  app.add_option("--device", device, "with serial: the line (else [imu_device].device)");
  app.add_option("--protocol", protocol, "with serial: kvh1750 (else [imu_device].protocol)");
  app.add_option("--baud", baud, "with serial: the line's rate (else [imu_device].baud)");
  app.add_option("--rate", options.rate, "with csv: sensor seconds per second")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--batch", options.batch, "samples per ImuBatch")->check(CLI::Range(1, 64));
  if (!startup.start(argc, argv)) return startup.exitCode();
  if (options.source == "csv") {
    if (options.file.empty()) return startup.fail("--source csv needs --file");
    auto reader = adapters::ImuCsvReader::open(options.file);
    if (!reader) return startup.fail(reader.error().message);
    startup.announce();
    return startup.run([&](dds::Participant& participant) {
      dds::WaitSet waitset(participant);
      startup.signals().notify(waitset);
      CsvAcquisition acquisition(startup.settings().crane_id, options, std::move(reader).value(),
                                 participant);
      acquisition.run(waitset);
    });
  }
  auto serial = readSerialOptions(startup.config());
  if (!serial) return startup.fail(serial.error().message);
  if (!device.empty()) serial.value().device = device;
  if (!protocol.empty()) serial.value().imu.protocol = protocol;
  if (baud != 0) serial.value().baud = baud;
  if (auto line = adapters::checkBaudRate(serial.value().baud); !line) {
    return startup.fail(line.error().message);
  }
  auto device_imu = deviceModel(serial.value());
  if (!device_imu) return startup.fail(device_imu.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    dds::WaitSet waitset(participant);
    startup.signals().notify(waitset);
    SerialAcquisition acquisition(startup.settings().crane_id, options, serial.value(),
                                  std::move(device_imu).value(), participant);
    acquisition.run(waitset);
  });
}
