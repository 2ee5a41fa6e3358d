#include "monorail/adapters/devices/kvh1750.hpp"

#include <algorithm>
#include <bit>

namespace monorail::adapters::kvh1750 {
namespace {

std::uint32_t readBigEndian32(const std::uint8_t* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) |
         (std::uint32_t{bytes[2]} << 8) | std::uint32_t{bytes[3]};
}

void writeBigEndian32(std::uint32_t value, std::uint8_t* bytes) {
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (24 - 8 * i));
}

float readFloat(const std::uint8_t* bytes) {
  return std::bit_cast<float>(readBigEndian32(bytes));
}

std::string failedSensors(std::uint8_t status) {
  static constexpr const char* kNames[8] = {"gyro x",  "gyro y",  "gyro z",  "",
                                            "accel x", "accel y", "accel z", ""};
  std::string failed;
  for (int bit = 0; bit < 8; ++bit) {
    if ((kAllSensorsValid >> bit & 1) == 0 || (status >> bit & 1) != 0) continue;
    failed += (failed.empty() ? "" : ", ") + std::string(kNames[bit]);
  }
  return failed + " failed the built-in test";
}

/// Compacting only past this many judged bytes keeps the copying rare.
constexpr std::size_t kCompactAfterBytes = 4096;

}  // namespace

std::uint32_t crc32Mpeg2(std::span<const std::uint8_t> bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const std::uint8_t byte : bytes) {
    crc ^= std::uint32_t{byte} << 24;
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 0x80000000u) ? (crc << 1) ^ 0x04C11DB7u : crc << 1;
  }
  return crc;
}

std::array<std::uint8_t, kFrameBytes> encode(const RawFrame& frame) {
  std::array<std::uint8_t, kFrameBytes> bytes{};
  std::copy(kHeader.begin(), kHeader.end(), bytes.begin());
  for (int axis = 0; axis < 3; ++axis) {
    writeBigEndian32(std::bit_cast<std::uint32_t>(frame.gyro[axis]), &bytes[4 + 4 * axis]);
    writeBigEndian32(std::bit_cast<std::uint32_t>(frame.accel[axis]), &bytes[16 + 4 * axis]);
  }
  bytes[28] = frame.status;
  bytes[29] = frame.sequence;
  const auto temperature = static_cast<std::uint16_t>(frame.temperature_c);
  bytes[30] = static_cast<std::uint8_t>(temperature >> 8);
  bytes[31] = static_cast<std::uint8_t>(temperature);
  writeBigEndian32(crc32Mpeg2(std::span(bytes).first(32)), &bytes[32]);
  return bytes;
}

void Decoder::push(std::span<const std::uint8_t> bytes) {
  if (start_ > kCompactAfterBytes) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void Decoder::reset() {
  buffer_.clear();
  start_ = 0;
}

void Decoder::consume(std::size_t count, bool skipped) {
  start_ += count;
  if (skipped) counts_.skipped_bytes += count;
}

std::optional<ImuFrame> Decoder::next() {
  for (;;) {
    const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(start_);
    const auto header = std::search(begin, buffer_.end(), kHeader.begin(), kHeader.end());
    if (header == buffer_.end()) {
      // A header may be cut by the end of what came: its first bytes wait for the rest.
      const std::size_t left = buffer_.size() - start_;
      consume(left > kHeader.size() - 1 ? left - (kHeader.size() - 1) : 0, true);
      return std::nullopt;
    }
    consume(static_cast<std::size_t>(header - begin), true);
    if (buffer_.size() - start_ < kFrameBytes) return std::nullopt;
    const std::uint8_t* frame = &buffer_[start_];
    if (crc32Mpeg2(std::span(frame, 32)) != readBigEndian32(frame + 32)) {
      // Not a frame, or a damaged one: the search goes on from the header's second byte, so
      // that a true frame starting inside this one is found.
      ++counts_.bad_checksums;
      consume(1, true);
      continue;
    }
    ImuFrame decoded = decodeAt(start_);
    consume(kFrameBytes, false);
    ++counts_.frames;
    return decoded;
  }
}

ImuFrame Decoder::decodeAt(std::size_t offset) const {
  const std::uint8_t* frame = &buffer_[offset];
  ImuFrame decoded;
  for (int axis = 0; axis < 3; ++axis) {
    decoded.gyro_i[axis] = readFloat(frame + 4 + 4 * axis);
    decoded.accel_i[axis] = readFloat(frame + 16 + 4 * axis);
  }
  const std::uint8_t status = frame[28];
  decoded.healthy = (status & kAllSensorsValid) == kAllSensorsValid;
  if (!decoded.healthy) decoded.fault = failedSensors(status);
  decoded.counter = frame[29];  // the temperature, bytes 30 and 31, is not used
  return decoded;
}

}  // namespace monorail::adapters::kvh1750
