#include "monorail/adapters/devices/imu_device.hpp"

#include <Eigen/LU>
#include <cmath>

#include "monorail/adapters/devices/kvh1750.hpp"

namespace monorail::adapters {
namespace {

/// The standard gravity that a device's g means (ISO 80000-3).
constexpr double kStandardGravity_mps2 = 9.80665;

}  // namespace

navigation::Result<std::unique_ptr<ImuFrameDecoder>> imuDecoderNamed(const std::string& name) {
  if (name == "kvh1750") return std::unique_ptr<ImuFrameDecoder>(new kvh1750::Decoder());
  return navigation::Error{"IMU protocol '" + name + "' is not known; known: kvh1750"};
}

navigation::Result<ImuOutput> imuOutputNamed(const std::string& name) {
  if (name == "increments") return ImuOutput::kIncrements;
  if (name == "rates") return ImuOutput::kRates;
  return navigation::Error{"IMU output '" + name + "' is not known; known: increments, rates"};
}

navigation::Result<navigation::Success> checkRotation(const Eigen::Matrix3d& C_bi) {
  constexpr double kTolerance = 1e-6;
  if (!C_bi.allFinite()) return navigation::Error{"the mounting has a value that is not finite"};
  const double orthogonality = (C_bi.transpose() * C_bi - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > kTolerance) {
    return navigation::Error{
        "the mounting is not orthonormal (|C^T C - I| = " + std::to_string(orthogonality) + ")"};
  }
  if (C_bi.determinant() < 0.0) {
    return navigation::Error{"the mounting is a reflection (determinant -1), not a rotation"};
  }
  return navigation::Success{};
}

navigation::Result<ImuDevice> ImuDevice::create(const ImuDeviceSettings& settings) {
  if (auto rotation = checkRotation(settings.C_bi); !rotation) return rotation.error();
  auto decoder = imuDecoderNamed(settings.protocol);
  if (!decoder) return decoder.error();
  return ImuDevice(settings, std::move(decoder).value());
}

ImuDevice::ImuDevice(const ImuDeviceSettings& settings, std::unique_ptr<ImuFrameDecoder> decoder)
    : settings_(settings),
      decoder_(std::move(decoder)),
      clock_(settings.clock, decoder_->counterModulus()) {}

void ImuDevice::reopened() {
  decoder_->reset();
  clock_.restartStream();
}

DeviceRead ImuDevice::take(std::span<const std::uint8_t> bytes, std::int64_t arrival_ns,
                           std::size_t queued_bytes) {
  DeviceRead read;
  decoder_->push(bytes);
  const double frame_bytes = static_cast<double>(decoder_->frameBytes());
  while (const auto frame = decoder_->next()) {
    const double frames_after =
        static_cast<double>(decoder_->unreadBytes() + queued_bytes) / frame_bytes;
    const auto came_ns = arrival_ns - std::llround(frames_after * clock_.period_s() * 1e9);
    auto stamp = clock_.stamp(frame->counter, came_ns);
    if (!stamp) {
      read.rejected.push_back(stamp.error().message);
      continue;
    }
    read.samples.push_back({toBody(*frame, stamp.value().t_ns), stamp.value().missed,
                            stamp.value().new_stream, frame->healthy, frame->fault});
  }
  for (; bad_checksums_seen_ < decoder_->counts().bad_checksums; ++bad_checksums_seen_) {
    read.rejected.push_back("a frame failed its CRC");
  }
  return read;
}

navigation::ImuSample ImuDevice::toBody(const ImuFrame& frame, std::int64_t t_ns) const {
  navigation::ImuSample sample;
  sample.t_ns = t_ns;
  sample.dtheta_b = settings_.C_bi * frame.gyro_i;
  sample.dv_b = settings_.C_bi * frame.accel_i;
  if (settings_.output == ImuOutput::kRates) {
    // Rates at the end of the period, times the period the clock measured: the increments
    // to first order, as the device's own integration would give them at this rate.
    const double period_s = clock_.period_s();
    sample.dtheta_b *= period_s;
    sample.dv_b *= kStandardGravity_mps2 * period_s;
  }
  return sample;
}

}  // namespace monorail::adapters
