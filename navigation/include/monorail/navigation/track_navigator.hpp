#pragma once
// The track-constrained navigation of one crane, offline: the inertial half
// (inertial_navigator.hpp) and the fusion half (track_fusion.hpp) in lockstep, as the SINS and
// RFID fusion services run them. Inputs go in in time order; every output follows from the
// inputs alone.
#include <optional>
#include <vector>

#include "monorail/navigation/inertial_navigator.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/track_fusion.hpp"
#include "monorail/navigation/track_map.hpp"
#include "monorail/navigation/track_navigator_config.hpp"

namespace monorail::navigation {

class TrackNavigator {
 public:
  /// `map` must outlive the navigator; `config` must be valid. The crane aligns standing at
  /// the configured chainage, hanging below the rail.
  TrackNavigator(const TrackMap& map, const TrackNavigatorConfig& config);

  /// One IMU sample (checked: finite, time increasing). Returns the fused state when the
  /// sample completes an update after the alignment, or the error of a failed alignment.
  Result<std::optional<FusedState>> addImu(const ImuSample& sample);
  /// One RFID read.
  void addRead(const RfidRead& read) { fusion_.addRead(read); }
  /// One reading of the drive.
  void addDrive(const DriveReading& reading) { fusion_.addDrive(reading); }

  std::vector<FixRecord> takeFixRecords() { return fusion_.takeFixRecords(); }
  std::vector<RfidEvent> takeRfidEvents() { return fusion_.takeRfidEvents(); }

 private:
  TrackNavigatorConfig config_;
  InertialNavigator inertial_;
  TrackFusion fusion_;
};

}  // namespace monorail::navigation
