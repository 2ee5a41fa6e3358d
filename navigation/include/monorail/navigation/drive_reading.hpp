#pragma once
// One reading of the crane's drive as crane control reports it (DriveState on DDS, drive.csv
// in files): the drive wheels' encoder or wheel speed, the brakes and the drive's mode.
#include <cstdint>
#include <optional>

namespace monorail::navigation {

enum class BrakeState { kReleased, kApplied, kFault };
enum class DriveMode { kStopped, kManual, kAutomatic };

/// DriveReading::fault_flags: what the drive itself reports.
inline constexpr std::uint32_t kDriveFaultEncoder = 1;   ///< its encoder (or speed) is not valid
inline constexpr std::uint32_t kDriveFaultBrake = 2;     ///< its brake state is not valid
inline constexpr std::uint32_t kDriveFaultTraction = 4;  ///< its traction drive has tripped

struct DriveReading {
  std::int64_t t_ns = 0;  ///< sensor time at which the encoder was latched, ns
  /// Cumulative count of the drive (or measuring) wheel's encoder; it wraps from 2^32 - 1 to 0.
  std::optional<std::uint32_t> encoder_count;
  /// The wheel's speed, where a drive reports speed instead of counts, m/s.
  std::optional<double> wheel_speed_mps;
  BrakeState brake = BrakeState::kReleased;
  DriveMode mode = DriveMode::kStopped;
  double commanded_speed_mps = 0.0;
  std::uint32_t fault_flags = 0;  ///< kDriveFault* bits
};

/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, DriveReading& r) {
  a(r.t_ns, r.encoder_count, r.wheel_speed_mps, r.brake, r.mode, r.commanded_speed_mps,
    r.fault_flags);
}

}  // namespace monorail::navigation
