#pragma once
// The KVH 1750 class of fibre-optic IMUs: a 36-byte big-endian binary frame per sample,
//   0  header 0xFE 0x81 0xFF 0x55
//   4  gyro x, y, z      IEEE-754 float: angle increment (rad) or rate (rad/s), as configured
//  16  accel x, y, z     float: velocity increment (m/s) or acceleration (g)
//  28  status           bit 0..2 gyro x, y, z valid; bit 4..6 accel x, y, z valid (1 = passed)
//  29  sequence         0 .. 127, one per sample, wrapping
//  30  temperature      int16, deg C
//  32  CRC-32/MPEG-2 of bytes 0 .. 31 (polynomial 0x04C11DB7, initial 0xFFFFFFFF, no
//      reflection, no final XOR)
// at 100 to 1000 Hz.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "monorail/adapters/devices/imu_protocol.hpp"

namespace monorail::adapters::kvh1750 {

inline constexpr std::size_t kFrameBytes = 36;
inline constexpr std::array<std::uint8_t, 4> kHeader{0xFE, 0x81, 0xFF, 0x55};
inline constexpr std::uint32_t kCounterModulus = 128;
/// The status bits of sensors that passed their built-in test: gyros 0..2, accelerometers 4..6.
inline constexpr std::uint8_t kAllSensorsValid = 0x77;

std::uint32_t crc32Mpeg2(std::span<const std::uint8_t> bytes);

/// One frame as the device writes it (the emulator and the tests write them).
struct RawFrame {
  std::array<float, 3> gyro{};
  std::array<float, 3> accel{};
  std::uint8_t status = kAllSensorsValid;
  std::uint8_t sequence = 0;
  std::int16_t temperature_c = 25;
};
std::array<std::uint8_t, kFrameBytes> encode(const RawFrame& frame);

class Decoder final : public ImuFrameDecoder {
 public:
  void push(std::span<const std::uint8_t> bytes) override;
  std::optional<ImuFrame> next() override;
  std::size_t unreadBytes() const override { return buffer_.size() - start_; }
  void reset() override;
  const DecoderCounts& counts() const override { return counts_; }
  std::uint32_t counterModulus() const override { return kCounterModulus; }
  std::size_t frameBytes() const override { return kFrameBytes; }

 private:
  /// Drops `count` bytes from the front of the buffer, counted as skipped when not a frame's.
  void consume(std::size_t count, bool skipped);
  ImuFrame decodeAt(std::size_t offset) const;

  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;  ///< the first byte not yet judged
  DecoderCounts counts_;
};

}  // namespace monorail::adapters::kvh1750
