// The serial IMU's edge: the KVH 1750 frame, the decoder's resynchronisation, the device clock
// against a synthetic device of known rate and jitter, the mounting, and the raw serial line
// on a pseudo-terminal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numeric>
#include <random>
#include <string_view>

#include "monorail/adapters/devices/device_clock.hpp"
#include "monorail/adapters/devices/imu_device.hpp"
#include "monorail/adapters/devices/kvh1750.hpp"
#include "monorail/adapters/devices/serial_port.hpp"

namespace monorail::adapters {
namespace {

std::vector<std::uint8_t> bytesOf(std::string_view text) {
  return {text.begin(), text.end()};
}

std::vector<std::uint8_t> frameBytes(std::uint8_t sequence, float gyro_x = 1e-5f,
                                     std::uint8_t status = kvh1750::kAllSensorsValid) {
  kvh1750::RawFrame frame;
  frame.gyro = {gyro_x, -2e-6f, 3e-7f};
  frame.accel = {1e-3f, -2e-3f, 0.0981f};
  frame.status = status;
  frame.sequence = sequence;
  frame.temperature_c = -12;
  const auto bytes = kvh1750::encode(frame);
  return {bytes.begin(), bytes.end()};
}

void append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& bytes) {
  to.insert(to.end(), bytes.begin(), bytes.end());
}

std::vector<ImuFrame> drain(ImuFrameDecoder& decoder) {
  std::vector<ImuFrame> frames;
  while (auto frame = decoder.next()) frames.push_back(*frame);
  return frames;
}

TEST(Kvh1750, CrcIsMpeg2sCheckValue) {
  // The check value of CRC-32/MPEG-2 (the catalogue of parametrised CRCs): "123456789".
  EXPECT_EQ(kvh1750::crc32Mpeg2(bytesOf("123456789")), 0x0376E6E7u);
}

TEST(Kvh1750, FrameIsBigEndianWithHeaderAndCrcOfItsFirst32Bytes) {
  const auto bytes = frameBytes(5, 1.0f);
  ASSERT_EQ(bytes.size(), 36u);
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 4),
            (std::vector<std::uint8_t>{0xFE, 0x81, 0xFF, 0x55}));
  // 1.0f is 0x3F800000, most significant byte first.
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin() + 4, bytes.begin() + 8),
            (std::vector<std::uint8_t>{0x3F, 0x80, 0x00, 0x00}));
  EXPECT_EQ(bytes[29], 5);
  const std::uint32_t crc = std::uint32_t{bytes[32]} << 24 | std::uint32_t{bytes[33]} << 16 |
                            std::uint32_t{bytes[34]} << 8 | bytes[35];
  EXPECT_EQ(crc, kvh1750::crc32Mpeg2(std::span(bytes).first(32)));
}

TEST(Kvh1750, DecodesWhatWasEncoded) {
  kvh1750::Decoder decoder;
  decoder.push(frameBytes(127));
  const auto frames = drain(decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].counter, 127u);
  EXPECT_EQ(frames[0].gyro_i, Eigen::Vector3d(1e-5f, -2e-6f, 3e-7f));
  EXPECT_EQ(frames[0].accel_i, Eigen::Vector3d(1e-3f, -2e-3f, 0.0981f));
  EXPECT_TRUE(frames[0].healthy);
  EXPECT_EQ(decoder.counts().frames, 1u);
  EXPECT_EQ(decoder.counts().skipped_bytes, 0u);
}

TEST(Kvh1750, FindsFramesAfterGarbageCutFramesAndFalseHeaders) {
  kvh1750::Decoder decoder;
  std::vector<std::uint8_t> stream = bytesOf("line noise");
  append(stream, frameBytes(1));
  const auto cut = frameBytes(2);
  stream.insert(stream.end(), cut.begin(), cut.begin() + 20);  // the device reset mid-frame
  append(stream, {0xFE, 0x81, 0xFF, 0x55, 0x00});              // a header in the data
  append(stream, frameBytes(3));
  decoder.push(stream);
  const auto frames = drain(decoder);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].counter, 1u);
  EXPECT_EQ(frames[1].counter, 3u);
  // The two false starts are frames whose CRC failed; every byte not of a good frame skipped.
  EXPECT_EQ(decoder.counts().bad_checksums, 2u);
  EXPECT_EQ(decoder.counts().skipped_bytes, 10u + 20u + 5u);
}

TEST(Kvh1750, ACorruptedFrameIsCountedAndTheNextOneFound) {
  kvh1750::Decoder decoder;
  auto damaged = frameBytes(1);
  damaged[10] ^= 0x04;  // one bit flipped on the line
  std::vector<std::uint8_t> stream = damaged;
  append(stream, frameBytes(2));
  decoder.push(stream);
  const auto frames = drain(decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].counter, 2u);
  EXPECT_EQ(decoder.counts().bad_checksums, 1u);
  EXPECT_EQ(decoder.counts().skipped_bytes, 36u);
}

TEST(Kvh1750, AFrameArrivingByteByByteIsFoundOnce) {
  kvh1750::Decoder decoder;
  std::size_t found = 0;
  for (const std::uint8_t byte : frameBytes(9)) {
    decoder.push(std::span(&byte, 1));
    found += drain(decoder).size();
  }
  EXPECT_EQ(found, 1u);
  EXPECT_EQ(decoder.counts().skipped_bytes, 0u);
}

TEST(Kvh1750, FailedBuiltInTestNamesTheSensors) {
  kvh1750::Decoder decoder;
  decoder.push(frameBytes(1, 1e-5f, kvh1750::kAllSensorsValid & ~0x02 & ~0x40));
  const auto frames = drain(decoder);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_FALSE(frames[0].healthy);
  EXPECT_EQ(frames[0].fault, "gyro y, accel z failed the built-in test");
}

TEST(ImuProtocols, AnUnknownProtocolIsRefusedNamingTheKnownOnes) {
  const auto decoder = imuDecoderNamed("xsens-mti");
  ASSERT_FALSE(decoder);
  EXPECT_EQ(decoder.error().message, "IMU protocol 'xsens-mti' is not known; known: kvh1750");
}

// A synthetic device: sample k at k / rate on its own crystal, arriving after a fixed latency
// plus an exponential jitter.
struct SyntheticDevice {
  double rate_hz = 1000.0;
  double crystal_ppm = 80.0;  // its rate's error: within the clock's 200 ppm tolerance
  double latency_s = 0.4e-3;  // 36 bytes at 921600 baud
  double jitter_mean_s = 0.3e-3;
  std::mt19937_64 random{7};

  double sampleTime_s(std::uint64_t k) const {
    return 1.0 + static_cast<double>(k) / (rate_hz * (1.0 + crystal_ppm * 1e-6));
  }
  std::int64_t arrival_ns(std::uint64_t k) {
    std::exponential_distribution<double> jitter(1.0 / jitter_mean_s);
    return std::llround((sampleTime_s(k) + latency_s + jitter(random)) * 1e9);
  }
};

double rms(const std::vector<double>& values) {
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double sum = 0.0;
  for (const double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / values.size());
}

TEST(DeviceClock, StampsFollowTheDevicesCrystalWithTheJitterFiltered) {
  SyntheticDevice device;
  DeviceClock clock({.nominal_rate_hz = 1000.0, .latency_s = device.latency_s}, 128);
  std::vector<double> raw_error_s, stamped_error_s;
  std::int64_t previous_ns = 0;
  double worst_interval_error = 0.0;
  for (std::uint64_t k = 0; k < 30'000; ++k) {
    const std::int64_t arrival_ns = device.arrival_ns(k);
    const auto stamp = clock.stamp(static_cast<std::uint32_t>(k % 128), arrival_ns);
    ASSERT_TRUE(stamp) << stamp.error().message;
    ASSERT_EQ(stamp.value().missed, 0u);
    if (k > 0) {
      const double interval_s = (stamp.value().t_ns - previous_ns) / 1e9;
      worst_interval_error = std::max(worst_interval_error, std::abs(interval_s * 1000.0 - 1.0));
    }
    previous_ns = stamp.value().t_ns;
    if (k < 10'000) continue;  // the first 10 s: the fit settles and the first delay fades
    raw_error_s.push_back(arrival_ns / 1e9 - device.sampleTime_s(k));
    stamped_error_s.push_back(stamp.value().t_ns / 1e9 - device.sampleTime_s(k));
  }
  // The period learnt: the crystal's 80 ppm, to a few ppm (the fit's slope over 60 s of 0.3 ms
  // jitter has a spread of about 0.3e-3 * sqrt(12 / N^3) / period, N = 6e4: 0.07 ppm).
  EXPECT_NEAR(clock.period_s() * 1000.0, 1.0 / 1.00008, 2e-6);
  // Intervals stay within the period's tolerance of 200 ppm, the slew of 500 ppm and the
  // rounding to 1 ns (1 ppm at 1 kHz) of the nominal period.
  EXPECT_LT(worst_interval_error, 701e-6);
  // The exponential jitter's spread is its mean, 300 us; stamps keep a few us of it.
  EXPECT_NEAR(rms(raw_error_s), 300e-6, 30e-6);
  EXPECT_LT(rms(stamped_error_s), 10e-6);
  // The stamps' mean offset is the jitter's mean (the fit is through the mean delay).
  const double mean_offset_s =
      std::accumulate(stamped_error_s.begin(), stamped_error_s.end(), 0.0) / stamped_error_s.size();
  EXPECT_NEAR(mean_offset_s, device.jitter_mean_s, 30e-6);
}

TEST(DeviceClock, CountsSamplesLostAcrossTheCountersWrap) {
  SyntheticDevice device;
  device.jitter_mean_s = 1e-5;
  DeviceClock clock({.nominal_rate_hz = 1000.0}, 128);
  ASSERT_TRUE(clock.stamp(120, device.arrival_ns(120)));
  // 121 .. 129 lost: the counter goes from 120 to 130 % 128 = 2.
  const auto after_drop = clock.stamp(2, device.arrival_ns(130));
  ASSERT_TRUE(after_drop);
  EXPECT_EQ(after_drop.value().missed, 9u);
  // 300 lost: the counter alone says 44 (131 % 128 = 3 -> 431 % 128 = 47); after more than
  // half a cycle of silence a new stream starts, and the time tells what was lost.
  const auto after_outage = clock.stamp(431 % 128, device.arrival_ns(431));
  ASSERT_TRUE(after_outage);
  EXPECT_TRUE(after_outage.value().new_stream);
  EXPECT_EQ(after_outage.value().missed, 300u);
  EXPECT_NEAR((after_outage.value().t_ns - after_drop.value().t_ns) / 1e6, 301.0, 0.5);
}

TEST(DeviceClock, RefusesADuplicateAndACounterOutOfRange) {
  DeviceClock clock({.nominal_rate_hz = 1000.0}, 128);
  ASSERT_TRUE(clock.stamp(7, 1'000'000'000));
  const auto duplicate = clock.stamp(7, 1'000'100'000);
  ASSERT_FALSE(duplicate);
  EXPECT_EQ(duplicate.error().message, "sample counter 7 repeats the last: a duplicate frame");
  const auto beyond = clock.stamp(128, 1'001'000'000);
  ASSERT_FALSE(beyond);
  EXPECT_EQ(beyond.error().message, "sample counter 128 beyond its range 0..127");
  EXPECT_TRUE(clock.stamp(8, 1'001'000'000));
}

TEST(DeviceClock, ANewStreamStartsAtItsFirstArrival) {
  DeviceClock clock({.nominal_rate_hz = 100.0, .latency_s = 0.002}, 128);
  ASSERT_TRUE(clock.stamp(0, 5'000'000'000));
  ASSERT_TRUE(clock.stamp(1, 5'010'000'000));
  clock.restartStream();
  const auto first = clock.stamp(0, 9'000'000'000);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first.value().new_stream);
  EXPECT_EQ(first.value().missed, 0u);
  EXPECT_EQ(first.value().t_ns, 9'000'000'000 - 2'000'000);
}

TEST(Mounting, ARotationIsTakenAndAnythingElseRefused) {
  EXPECT_TRUE(checkRotation(Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(checkRotation(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix()));
  Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity();
  reflection(2, 2) = -1.0;
  EXPECT_EQ(checkRotation(reflection).error().message,
            "the mounting is a reflection (determinant -1), not a rotation");
  EXPECT_EQ(checkRotation(1.01 * Eigen::Matrix3d::Identity()).error().message.substr(0, 31),
            "the mounting is not orthonormal");
  Eigen::Matrix3d not_finite = Eigen::Matrix3d::Identity();
  not_finite(0, 1) = std::nan("");
  EXPECT_FALSE(checkRotation(not_finite));
}

TEST(ImuDevice, RotatesIntoTheBodyAndTurnsRatesIntoIncrements) {
  ImuDeviceSettings settings;
  settings.output = ImuOutput::kRates;
  settings.clock.nominal_rate_hz = 100.0;
  // The IMU mounted turned 90 deg about z: its x axis points along the body's y.
  settings.C_bi = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  auto device = ImuDevice::create(settings);
  ASSERT_TRUE(device) << device.error().message;
  kvh1750::RawFrame frame;
  frame.gyro = {0.5f, 0.0f, 0.0f};   // rad/s about the IMU's x
  frame.accel = {0.0f, 0.0f, 1.0f};  // 1 g along z
  const auto bytes = kvh1750::encode(frame);
  const DeviceRead read = device.value().take(bytes, 1'000'000'000);
  ASSERT_EQ(read.samples.size(), 1u);
  EXPECT_TRUE(read.samples[0].new_stream);
  const navigation::ImuSample& sample = read.samples[0].sample;
  EXPECT_NEAR(sample.dtheta_b.x(), 0.0, 1e-12);
  EXPECT_NEAR(sample.dtheta_b.y(), 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(sample.dv_b.z(), 9.80665 * 0.01, 1e-12);
}

TEST(ImuDevice, BackDatesABacklogInsteadOfTakingItForSamplesLost) {
  // GIVEN a device at 1 kHz read frame by frame, then not read for 150 ms (the reader was
  // late), then frame by frame again
  ImuDeviceSettings settings;
  settings.clock.nominal_rate_hz = 1000.0;
  auto device = ImuDevice::create(settings);
  ASSERT_TRUE(device);
  std::vector<DeviceSample> samples;
  const auto read = [&](std::uint32_t first, std::uint32_t count, std::int64_t at_ns) {
    std::vector<std::uint8_t> bytes;
    for (std::uint32_t k = first; k < first + count; ++k) append(bytes, frameBytes(k % 128));
    const DeviceRead got = device.value().take(bytes, at_ns);
    samples.insert(samples.end(), got.samples.begin(), got.samples.end());
  };
  const std::int64_t start_ns = 1'000'000'000;
  for (std::uint32_t k = 0; k < 100; ++k) read(k, 1, start_ns + k * 1'000'000);
  // WHEN frames 100 to 249 come in one read, at the time of the last
  read(100, 150, start_ns + 249 * 1'000'000);
  for (std::uint32_t k = 250; k < 300; ++k) read(k, 1, start_ns + k * 1'000'000);
  // THEN none is taken for lost, no new stream starts, and the stamps stay a period apart
  ASSERT_EQ(samples.size(), 300u);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    EXPECT_EQ(samples[k].missed_before, 0u) << k;
    EXPECT_FALSE(samples[k].new_stream) << k;
    EXPECT_NEAR((samples[k].sample.t_ns - samples[k - 1].sample.t_ns) / 1e6, 1.0, 701e-6) << k;
  }
}

TEST(ImuDevice, ReportsBadFramesAndDuplicatesAsRejected) {
  auto device = ImuDevice::create({});
  ASSERT_TRUE(device);
  auto damaged = frameBytes(2);
  damaged[5] ^= 0x80;
  std::vector<std::uint8_t> stream = frameBytes(1);
  append(stream, frameBytes(1));
  append(stream, damaged);
  const DeviceRead read = device.value().take(stream, 1'000'000'000);
  EXPECT_EQ(read.samples.size(), 1u);
  EXPECT_EQ(read.rejected,
            (std::vector<std::string>{"sample counter 1 repeats the last: a duplicate frame",
                                      "a frame failed its CRC"}));
}

/// A pseudo-terminal pair: the test writes to the master as a device would.
struct PseudoTerminal {
  PseudoTerminal() {
    char name[64];
    EXPECT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
    path = name;
  }
  ~PseudoTerminal() {
    if (master >= 0) close(master);
    if (slave >= 0) close(slave);
  }
  int master = -1;
  int slave = -1;
  std::string path;
};

TEST(SerialPort, ReadsRawBytesAndNoticesTheDeviceGoing) {
  PseudoTerminal terminal;
  auto port = SerialPort::open(terminal.path, 921600);
  ASSERT_TRUE(port) << port.error().message;
  close(terminal.slave);  // the port holds its own descriptor
  terminal.slave = -1;
  // Bytes a line discipline would take: carriage return, XOFF, end of file, delete.
  const std::vector<std::uint8_t> sent{0x0D, 0x13, 0x04, 0x7F, 0xFE, 0x00};
  ASSERT_EQ(write(terminal.master, sent.data(), sent.size()), 6);
  std::vector<std::uint8_t> received(64);
  std::size_t got = 0;
  for (int attempt = 0; attempt < 10 && got < sent.size(); ++attempt) {
    const auto count = port.value().read(std::span(received).subspan(got), /*timeout_ms=*/100);
    ASSERT_TRUE(count) << count.error().message;
    got += count.value();
  }
  received.resize(got);
  EXPECT_EQ(received, sent);
  const auto quiet = port.value().read(received, 10);
  ASSERT_TRUE(quiet);
  EXPECT_EQ(quiet.value(), 0u);
  close(terminal.master);
  terminal.master = -1;
  EXPECT_FALSE(port.value().read(received, 100));
}

TEST(SerialPort, RefusesAMissingDeviceAndAnOddBaudRate) {
  const auto missing = SerialPort::open("/nonexistent/ttyKVH", 921600);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "/nonexistent/ttyKVH: cannot open: No such file or directory");
  PseudoTerminal terminal;
  const auto odd = SerialPort::open(terminal.path, 1000000);
  ASSERT_FALSE(odd);
  EXPECT_NE(odd.error().message.find("baud rate 1000000 is not one of"), std::string::npos);
  const auto not_a_tty = SerialPort::open("/dev/null", 921600);
  ASSERT_FALSE(not_a_tty);
  EXPECT_NE(not_a_tty.error().message.find("/dev/null: not a serial line"), std::string::npos);
}

}  // namespace
}  // namespace monorail::adapters
