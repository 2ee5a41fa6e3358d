#pragma once
// The track-constrained fusion of one crane, without its DDS: NavState, RfidRead and DriveState in;
// NavCorrection, FusedPose and RailFix out. monorail-rfid-fusion hosts it on DDS;
// reprocessing feeds it a SinsNode's states and a capture's reads.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "monorail.h"
#include "monorail/navigation/track_fusion.hpp"
#include "report.hpp"

namespace monorail::nodes {

struct FusionNodeSettings {
  std::string crane_id;
  navigation::TrackNavigatorConfig navigator;
  double restart_sigma_m = 10.0;  ///< the chainage sigma when the SINS aligns anew, m
};

struct FusionOutputs {
  std::function<void(const monorail_NavCorrection&)> correction;
  std::function<void(const monorail_FusedPose&)> pose;
  std::function<void(const monorail_RailFix&)> fix;
};

class FusionNode {
 public:
  FusionNode(const FusionNodeSettings& settings, const navigation::TrackMap& map, Report& report,
             FusionOutputs outputs);
  /// Reads are taken at the first update at or after their time, whenever they arrive.
  void onRead(const monorail_RfidRead& read);
  /// Crane control's drive, taken as reads are.
  void onDrive(const monorail_DriveState& drive);
  /// Each state of an update is answered at once with its correction. A new run (the SINS
  /// aligned anew) starts the fusion again where its last solution was.
  void onState(const monorail_NavState& state);

 private:
  void start(const monorail_NavState& state, const navigation::AlignmentResult& alignment);
  void send(const navigation::NavigationCorrection& correction);
  void publishPose(const monorail_NavState& state);
  void publishFixes();
  /// Logs and reports a change of what the fusion makes of the odometer.
  void noteOdometer();
  /// Counts the numbers a source skipped as samples lost.
  void followSequence(const char* topic, std::uint64_t sequence, std::uint64_t& last);

  FusionNodeSettings settings_;
  navigation::TrackFusion fusion_;
  Report& report_;
  FusionOutputs outputs_;
  std::uint64_t run_id_ = 0;
  std::uint64_t sequence_ = 0;
  std::map<std::int32_t, std::uint64_t> read_sequence_;  ///< by reader: each numbers its own
  std::uint64_t drive_sequence_ = 0;
  navigation::OdometerStatus odometer_ = navigation::OdometerStatus::kAbsent;
};

}  // namespace monorail::nodes
