#pragma once
// What an IMU's serial protocol gives the acquisition: frames found in a byte stream, each with
// the device's sample counter, its measurements in the IMU's own axes, and its built-in test.
// A protocol is one ImuFrameDecoder; imuDecoderNamed() is the one place that lists them, so a
// new protocol is a new class and a line there (docs/devices.md, "Another IMU protocol").
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

struct ImuFrame {
  std::uint32_t counter = 0;  ///< the device's sample counter, modulo counterModulus()
  /// In the IMU's axes and the units the device is set to (ImuOutput, imu_device.hpp).
  Eigen::Vector3d gyro_i = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_i = Eigen::Vector3d::Zero();
  bool healthy = true;  ///< every sensor passed the device's built-in test
  std::string fault;    ///< when not healthy: which sensors failed
};

/// Counters of what the byte stream held besides good frames.
struct DecoderCounts {
  std::uint64_t frames = 0;         ///< good frames
  std::uint64_t bad_checksums = 0;  ///< frames whose header was found but whose CRC failed
  std::uint64_t skipped_bytes = 0;  ///< bytes between frames: garbage, cut frames
};

class ImuFrameDecoder {
 public:
  virtual ~ImuFrameDecoder() = default;
  /// Appends bytes read from the line.
  virtual void push(std::span<const std::uint8_t> bytes) = 0;
  /// The next good frame in what was pushed, nullopt until more bytes come. Frames are found by
  /// their header and checksum, so garbage and cut frames cost only the bytes they took.
  virtual std::optional<ImuFrame> next() = 0;
  /// Bytes pushed and not yet taken: after a frame, those that came after it.
  virtual std::size_t unreadBytes() const = 0;
  /// Forgets what was pushed: a new connection's stream starts afresh.
  virtual void reset() = 0;
  virtual const DecoderCounts& counts() const = 0;
  /// The counter runs 0 .. modulus-1 and wraps.
  virtual std::uint32_t counterModulus() const = 0;
  /// The bytes of one frame, for the time it takes on the line.
  virtual std::size_t frameBytes() const = 0;
};

/// The decoder of protocol `name` (today "kvh1750"), or an error listing the known ones.
navigation::Result<std::unique_ptr<ImuFrameDecoder>> imuDecoderNamed(const std::string& name);

}  // namespace monorail::adapters
