#pragma once
// An IMU on a serial line, from bytes to samples: frames found by its protocol's decoder,
// stamped by the device clock, rotated from the IMU's axes into the body frame and turned
// into increments.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "monorail/adapters/devices/device_clock.hpp"
#include "monorail/adapters/devices/imu_protocol.hpp"
#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

/// What a frame's numbers are, as the device is set up: increments over the sample period or
/// rates at its end.
enum class ImuOutput {
  kIncrements,  ///< angle increments in rad, velocity increments in m/s
  kRates,       ///< angular rates in rad/s, accelerations in g
};
navigation::Result<ImuOutput> imuOutputNamed(const std::string& name);

struct ImuDeviceSettings {
  std::string protocol = "kvh1750";
  ImuOutput output = ImuOutput::kIncrements;
  /// The mounting: a vector in the IMU's axes times this is the same vector in the body frame
  /// (x forward, y left, z up). A rotation: orthonormal with determinant +1.
  Eigen::Matrix3d C_bi = Eigen::Matrix3d::Identity();
  DeviceClockSettings clock;
};

/// Whether `C_bi` is a rotation, to 1e-6; else what is wrong with it.
navigation::Result<navigation::Success> checkRotation(const Eigen::Matrix3d& C_bi);

struct DeviceSample {
  navigation::ImuSample sample;     ///< body frame, stamped in host time
  std::uint64_t missed_before = 0;  ///< samples the counter says were lost before this one
  bool new_stream = false;          ///< the first after the device was (re)opened
  bool healthy = true;              ///< every sensor passed its built-in test
  std::string fault;                ///< when not healthy, which failed
};

/// What one read of the line gave.
struct DeviceRead {
  std::vector<DeviceSample> samples;
  std::vector<std::string> rejected;  ///< frames dropped, each with the reason
};

class ImuDevice {
 public:
  static navigation::Result<ImuDevice> create(const ImuDeviceSettings& settings);

  /// The frames that `bytes`, read at `arrival_ns` (CLOCK_MONOTONIC) with `queued_bytes` more
  /// waiting on the line, completed. A frame followed by others came earlier than the read by
  /// their number of sample periods: a device streams at its rate, so a backlog (the reader
  /// was late) is back-dated, not taken for samples lost.
  DeviceRead take(std::span<const std::uint8_t> bytes, std::int64_t arrival_ns,
                  std::size_t queued_bytes = 0);
  /// The device was opened again: a new stream of bytes and of sample times.
  void reopened();
  const DecoderCounts& counts() const { return decoder_->counts(); }

 private:
  ImuDevice(const ImuDeviceSettings& settings, std::unique_ptr<ImuFrameDecoder> decoder);
  navigation::ImuSample toBody(const ImuFrame& frame, std::int64_t t_ns) const;

  ImuDeviceSettings settings_;
  std::unique_ptr<ImuFrameDecoder> decoder_;
  DeviceClock clock_;
  std::uint64_t bad_checksums_seen_ = 0;
};

}  // namespace monorail::adapters
