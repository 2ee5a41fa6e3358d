#pragma once
// One conversion per topic between the generated IDL types and the navigation's. What comes in
// is checked: a sample with a non-finite number, an unterminated or empty key, or a sequence out
// of bounds is an error that names the topic, the crane and the sequence number.
#include <cstdint>
#include <string>
#include <vector>

#include "monorail.h"
#include "monorail/navigation/inertial_navigator.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/rfid_read.hpp"
#include "monorail/navigation/stop_advisor.hpp"
#include "monorail/navigation/track_fusion.hpp"

namespace monorail::dds {

/// Copies `text` into a bounded IDL string; an error when it does not fit or is empty.
navigation::Result<navigation::Success> copyKey(char* out, std::size_t capacity,
                                                const std::string& text, const char* what);
/// A bounded IDL string as text; an error when it is not terminated inside its bound.
navigation::Result<std::string> keyText(const char* in, std::size_t capacity, const char* what);

// ImuBatch. The batch's buffer points into `storage`, which must outlive the write.
void toDds(const std::string& crane_id, std::uint64_t sequence,
           const std::vector<navigation::ImuSample>& samples, std::uint32_t status_flags,
           std::vector<monorail_ImuIncrement>& storage, monorail_ImuBatch& out);
navigation::Result<std::vector<navigation::ImuSample>> fromDds(const monorail_ImuBatch& in);

// NavState: an alignment's result, or an update, with the calibration the strapdown applies.
// The covariance's buffer points into `storage`.
void toDds(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
           std::int64_t sample_period_ns, const navigation::InertialOutput& output,
           const navigation::ImuCalibration& calibration, std::vector<double>& storage,
           monorail_NavState& out);
/// The aligning heartbeat: no state yet.
void toDdsAligning(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
                   std::int64_t t_ns, monorail_NavState& out);
navigation::Result<navigation::InertialOutput> fromDds(const monorail_NavState& in);

// NavCorrection.
void toDds(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
           const navigation::NavigationCorrection& correction, monorail_NavCorrection& out);
navigation::Result<navigation::NavigationCorrection> fromDds(const monorail_NavCorrection& in);

// RfidRead.
void toDds(const std::string& crane_id, std::uint64_t sequence, const navigation::RfidRead& read,
           monorail_RfidRead& out);
navigation::Result<navigation::RfidRead> fromDds(const monorail_RfidRead& in);

// DriveState.
void toDds(const std::string& crane_id, std::uint64_t sequence,
           const navigation::DriveReading& reading, monorail_DriveState& out);
navigation::Result<navigation::DriveReading> fromDds(const monorail_DriveState& in);

// RailFix, from what the fusion made of a pass or of a tag event.
void toDds(const std::string& crane_id, const navigation::FixRecord& fix, monorail_RailFix& out);
void toDds(const std::string& crane_id, const navigation::RfidEvent& event, monorail_RailFix& out);

// FusedPose, numbered as the NavState it reflects.
struct PoseOrigin {
  std::uint64_t run_id = 0;
  std::uint64_t sequence_number = 0;
  std::int64_t input_t_ns = 0;  ///< the last IMU sample it reflects
};
void toDds(const std::string& crane_id, const navigation::FusedState& state,
           const PoseOrigin& origin, monorail_FusedPose& out);
navigation::Result<navigation::FusedState> fromDds(const monorail_FusedPose& in);

// StopTarget.
navigation::Result<navigation::Success> toDds(const std::string& crane_id,
                                              const navigation::StopTarget& target,
                                              monorail_StopTarget& out);
navigation::Result<navigation::StopTarget> fromDds(const monorail_StopTarget& in);

// StopAdvisory, with the time of the last IMU sample it reflects.
void toDds(const std::string& crane_id, const navigation::StopAdvisory& advisory,
           std::int64_t input_t_ns, monorail_StopAdvisory& out);
navigation::Result<navigation::StopAdvisory> fromDds(const monorail_StopAdvisory& in);

}  // namespace monorail::dds
