#include "monorail/adapters/dds/convert.hpp"

#include <cmath>
#include <cstring>
#include <iterator>

namespace monorail::dds {

namespace {

template <std::size_t N>
void copyArray(const Eigen::Vector3d& v, double (&out)[N]) {
  static_assert(N == 3);
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
Eigen::Vector3d vector3(const double (&in)[3]) {
  return {in[0], in[1], in[2]};
}
void copyQuaternion(const Eigen::Quaterniond& q, double (&out)[4]) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}
Eigen::Quaterniond quaternion(const double (&in)[4]) {
  return Eigen::Quaterniond(in[0], in[1], in[2], in[3]);
}

template <std::size_t N>
bool allFinite(const double (&values)[N]) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// An enumeration's value as the wire holds it, 32 bits: read as the C enumeration, a value
/// outside its enumerators would be undefined behaviour in C++.
template <typename Enum>
std::int32_t wireValue(const Enum& field) {
  static_assert(sizeof(Enum) == sizeof(std::int32_t));
  std::int32_t value = 0;
  std::memcpy(&value, &field, sizeof value);
  return value;
}

/// "ImuBatch crane 7 sequence 12: " to begin an error.
std::string where(const char* topic, const char* crane_id, std::size_t capacity,
                  std::uint64_t sequence) {
  const std::size_t length = strnlen(crane_id, capacity);
  return std::string(topic) + " crane '" + std::string(crane_id, length) + "' sequence " +
         std::to_string(sequence) + ": ";
}

/// "FusedPose crane 7 at 12000000 ns: ", for topics without a sequence number.
std::string whereAt(const char* topic, const char* crane_id, std::size_t capacity,
                    std::int64_t t_ns) {
  const std::size_t length = strnlen(crane_id, capacity);
  return std::string(topic) + " crane '" + std::string(crane_id, length) + "' at " +
         std::to_string(t_ns) + " ns: ";
}

/// A unit quaternion from the wire: finite and of norm 1 within 1e-6, then normalised.
navigation::Result<Eigen::Quaterniond> unitQuaternion(const double (&in)[4],
                                                      const std::string& at) {
  if (!allFinite(in)) return navigation::Error{at + "attitude is not finite"};
  const Eigen::Quaterniond q = quaternion(in);
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    return navigation::Error{at + "attitude quaternion has norm " + std::to_string(q.norm())};
  }
  return q;
}

navigation::Result<navigation::Geodetic> geodetic(double lat_rad, double lon_rad, double h_m,
                                                  const std::string& at) {
  if (!std::isfinite(lat_rad) || !std::isfinite(lon_rad) || !std::isfinite(h_m) ||
      std::abs(lat_rad) > M_PI / 2 || std::abs(lon_rad) > M_PI || std::abs(h_m) > 1e5) {
    return navigation::Error{at + "position is not finite or out of range"};
  }
  return navigation::Geodetic{lat_rad, lon_rad, h_m};
}

}  // namespace

navigation::Result<navigation::Success> copyKey(char* out, std::size_t capacity,
                                                const std::string& text, const char* what) {
  if (text.empty() || text.size() >= capacity) {
    return navigation::Error{std::string(what) + " must have 1 to " + std::to_string(capacity - 1) +
                             " characters: '" + text + "'"};
  }
  std::memcpy(out, text.c_str(), text.size() + 1);
  return navigation::Success{};
}

navigation::Result<std::string> keyText(const char* in, std::size_t capacity, const char* what) {
  const std::size_t length = strnlen(in, capacity);
  if (length == capacity) return navigation::Error{std::string(what) + " is not terminated"};
  return std::string(in, length);
}

void toDds(const std::string& crane_id, std::uint64_t sequence,
           const std::vector<navigation::ImuSample>& samples, std::uint32_t status_flags,
           std::vector<monorail_ImuIncrement>& storage, monorail_ImuBatch& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.sequence_number = sequence;
  out.status_flags = status_flags;
  storage.resize(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    storage[i].t_ns = samples[i].t_ns;
    copyArray(samples[i].dtheta_b, storage[i].dtheta_rad);
    copyArray(samples[i].dv_b, storage[i].dv_mps);
  }
  out.sensor_t_ns = samples.empty() ? 0 : samples.back().t_ns;
  out.samples._buffer = storage.data();
  out.samples._length = static_cast<std::uint32_t>(storage.size());
  out.samples._maximum = out.samples._length;
  out.samples._release = false;
}

navigation::Result<std::vector<navigation::ImuSample>> fromDds(const monorail_ImuBatch& in) {
  const std::string at = where("ImuBatch", in.crane_id, sizeof in.crane_id, in.sequence_number);
  if (in.samples._length > monorail_MAX_IMU_SAMPLES) {
    return navigation::Error{at + "more samples than the bound"};
  }
  std::vector<navigation::ImuSample> samples;
  samples.reserve(in.samples._length);
  for (std::uint32_t i = 0; i < in.samples._length; ++i) {
    const monorail_ImuIncrement& s = in.samples._buffer[i];
    if (!allFinite(s.dtheta_rad) || !allFinite(s.dv_mps)) {
      return navigation::Error{at + "sample " + std::to_string(i) + " is not finite"};
    }
    samples.push_back({s.t_ns, vector3(s.dtheta_rad), vector3(s.dv_mps)});
  }
  return samples;
}

void toDdsAligning(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
                   std::int64_t t_ns, monorail_NavState& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.run_id = run_id;
  out.sequence_number = sequence;
  out.t_ns = t_ns;
  out.mode = monorail_NAV_ALIGNING;
  out.q_nb[0] = 1.0;
}

void toDds(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
           std::int64_t sample_period_ns, const navigation::InertialOutput& output,
           const navigation::ImuCalibration& calibration, std::vector<double>& storage,
           monorail_NavState& out) {
  const navigation::EarthNavState& state =
      output.alignment ? output.alignment->state : output.update->state;
  toDdsAligning(crane_id, run_id, sequence, state.t_ns, out);
  out.mode = output.alignment ? monorail_NAV_ALIGNED : monorail_NAV_NAVIGATING;
  out.sample_period_ns = sample_period_ns;
  copyQuaternion(state.q_nb, out.q_nb);
  copyArray(state.v_n, out.v_enu_mps);
  out.lat_rad = state.position.lat_rad;
  out.lon_rad = state.position.lon_rad;
  out.h_m = state.position.h_m;
  copyArray(calibration.gyro.bias, out.gyro_bias_radps);
  copyArray(calibration.accel.bias, out.accel_bias_mps2);
  storage.clear();
  out.input_t_ns = state.t_ns;
  if (output.update) {
    out.input_t_ns = output.update->input_t_ns;
    copyArray(output.update->f_n, out.f_enu_mps2);
    out.dt_s = output.update->dt_s;
  } else {
    const navigation::AlignmentResult& aligned = *output.alignment;
    storage.assign(aligned.covariance.data(),
                   aligned.covariance.data() + aligned.covariance.size());
  }
  out.alignment_covariance._buffer = storage.data();
  out.alignment_covariance._length = static_cast<std::uint32_t>(storage.size());
  out.alignment_covariance._maximum = out.alignment_covariance._length;
  out.alignment_covariance._release = false;
}

navigation::Result<navigation::InertialOutput> fromDds(const monorail_NavState& in) {
  const std::string at = where("NavState", in.crane_id, sizeof in.crane_id, in.sequence_number);
  const auto q = unitQuaternion(in.q_nb, at);
  if (!q) return q.error();
  const auto position = geodetic(in.lat_rad, in.lon_rad, in.h_m, at);
  if (!position) return position.error();
  if (!allFinite(in.v_enu_mps) || !allFinite(in.f_enu_mps2) || !allFinite(in.gyro_bias_radps) ||
      !allFinite(in.accel_bias_mps2)) {
    return navigation::Error{at + "velocity, specific force or biases are not finite"};
  }
  const navigation::EarthNavState state{in.t_ns, q.value(), vector3(in.v_enu_mps),
                                        position.value()};
  navigation::InertialOutput output;
  if (in.mode == monorail_NAV_ALIGNED) {
    constexpr std::uint32_t kCovarianceSize =
        navigation::error_state::kSize * navigation::error_state::kSize;
    if (in.alignment_covariance._length != kCovarianceSize) {
      return navigation::Error{at + "an alignment needs its 15 x 15 covariance, got " +
                               std::to_string(in.alignment_covariance._length) + " values"};
    }
    navigation::AlignmentResult aligned;
    aligned.state = state;
    aligned.estimated_biases.gyro.bias = vector3(in.gyro_bias_radps);
    aligned.estimated_biases.accel.bias = vector3(in.accel_bias_mps2);
    for (std::uint32_t i = 0; i < kCovarianceSize; ++i) {
      const double value = in.alignment_covariance._buffer[i];
      if (!std::isfinite(value)) return navigation::Error{at + "covariance is not finite"};
      aligned.covariance.data()[i] = value;
    }
    output.alignment = aligned;
  } else if (in.mode == monorail_NAV_NAVIGATING) {
    if (!(in.dt_s > 0.0 && in.dt_s < 1.0)) {
      return navigation::Error{at + "update interval out of range"};
    }
    output.update =
        navigation::InertialUpdate{state, in.input_t_ns, vector3(in.f_enu_mps2), in.dt_s};
  } else {
    return navigation::Error{at + "no state while aligning"};
  }
  return output;
}

void toDds(const std::string& crane_id, std::uint64_t run_id, std::uint64_t sequence,
           const navigation::NavigationCorrection& correction, monorail_NavCorrection& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.run_id = run_id;
  out.sequence_number = sequence;
  out.t_ns = correction.state.t_ns;
  copyQuaternion(correction.state.q_nb, out.q_nb);
  copyArray(correction.state.v_n, out.v_enu_mps);
  out.lat_rad = correction.state.position.lat_rad;
  out.lon_rad = correction.state.position.lon_rad;
  out.h_m = correction.state.position.h_m;
  copyArray(correction.calibration.gyro.bias, out.gyro_bias_radps);
  copyArray(correction.calibration.accel.bias, out.accel_bias_mps2);
}

navigation::Result<navigation::NavigationCorrection> fromDds(const monorail_NavCorrection& in) {
  const std::string at =
      where("NavCorrection", in.crane_id, sizeof in.crane_id, in.sequence_number);
  const auto q = unitQuaternion(in.q_nb, at);
  if (!q) return q.error();
  const auto position = geodetic(in.lat_rad, in.lon_rad, in.h_m, at);
  if (!position) return position.error();
  if (!allFinite(in.v_enu_mps) || !allFinite(in.gyro_bias_radps) ||
      !allFinite(in.accel_bias_mps2)) {
    return navigation::Error{at + "velocity or biases are not finite"};
  }
  navigation::NavigationCorrection correction;
  correction.state = {in.t_ns, q.value(), vector3(in.v_enu_mps), position.value()};
  correction.calibration.gyro.bias = vector3(in.gyro_bias_radps);
  correction.calibration.accel.bias = vector3(in.accel_bias_mps2);
  return correction;
}

void toDds(const std::string& crane_id, std::uint64_t sequence, const navigation::RfidRead& read,
           monorail_RfidRead& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.sequence_number = sequence;
  out.t_ns = read.t_ns;
  out.reader_id = read.reader_id;
  out.antenna = read.antenna;
  static_cast<void>(copyKey(out.epc, sizeof out.epc, read.epc, "epc"));
  out.rssi_dbm = read.rssi_dbm;
}

navigation::Result<navigation::RfidRead> fromDds(const monorail_RfidRead& in) {
  const std::string at = where("RfidRead", in.crane_id, sizeof in.crane_id, in.sequence_number);
  auto epc = keyText(in.epc, sizeof in.epc, "epc");
  if (!epc) return navigation::Error{at + epc.error().message};
  if (epc.value().empty()) return navigation::Error{at + "epc is empty"};
  if (!std::isfinite(in.rssi_dbm) || in.rssi_dbm < -150.0 || in.rssi_dbm > 30.0) {
    return navigation::Error{at + "rssi_dbm is not finite or out of range"};
  }
  return navigation::RfidRead{in.t_ns, in.reader_id, std::move(epc).value(), in.antenna,
                              in.rssi_dbm};
}

// The navigation's enumerations list their values in the IDL's order.
static_assert(static_cast<int>(navigation::BrakeState::kFault) == monorail_BRAKE_FAULT);
static_assert(static_cast<int>(navigation::DriveMode::kAutomatic) == monorail_DRIVE_AUTOMATIC);
static_assert(static_cast<int>(navigation::OdometerStatus::kFaultReported) ==
              monorail_ODOMETER_FAULT_REPORTED);

void toDds(const std::string& crane_id, std::uint64_t sequence,
           const navigation::DriveReading& reading, monorail_DriveState& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.sequence_number = sequence;
  out.t_ns = reading.t_ns;
  out.has_encoder_count = reading.encoder_count.has_value();
  out.encoder_count = reading.encoder_count.value_or(0);
  out.has_wheel_speed = reading.wheel_speed_mps.has_value();
  out.wheel_speed_mps = reading.wheel_speed_mps.value_or(0.0);
  // The navigation's enumerations list their values in the IDL's order.
  out.brake = static_cast<monorail_BrakeState>(reading.brake);
  out.mode = static_cast<monorail_DriveMode>(reading.mode);
  out.commanded_speed_mps = reading.commanded_speed_mps;
  out.fault_flags = reading.fault_flags;
}

navigation::Result<navigation::DriveReading> fromDds(const monorail_DriveState& in) {
  const std::string at = where("DriveState", in.crane_id, sizeof in.crane_id, in.sequence_number);
  if (in.has_encoder_count && in.has_wheel_speed) {
    return navigation::Error{at + "both an encoder count and a wheel speed"};
  }
  constexpr double kMaxSpeed_mps = 100.0;
  const auto speed = [&](const char* field,
                         double value) -> navigation::Result<navigation::Success> {
    if (std::isfinite(value) && std::abs(value) <= kMaxSpeed_mps) return navigation::Success{};
    return navigation::Error{at + field + ": expected a finite speed within +-100 m/s, got " +
                             std::to_string(value)};
  };
  if (auto commanded = speed("commanded_speed_mps", in.commanded_speed_mps); !commanded) {
    return commanded.error();
  }
  if (in.has_wheel_speed) {
    if (auto wheel = speed("wheel_speed_mps", in.wheel_speed_mps); !wheel) return wheel.error();
  }
  if (const std::int32_t brake = wireValue(in.brake);
      brake < monorail_BRAKE_RELEASED || brake > monorail_BRAKE_FAULT) {
    return navigation::Error{at + "unknown brake state " + std::to_string(brake)};
  }
  if (const std::int32_t mode = wireValue(in.mode);
      mode < monorail_DRIVE_STOPPED || mode > monorail_DRIVE_AUTOMATIC) {
    return navigation::Error{at + "unknown drive mode " + std::to_string(mode)};
  }
  navigation::DriveReading reading;
  reading.t_ns = in.t_ns;
  if (in.has_encoder_count) reading.encoder_count = in.encoder_count;
  if (in.has_wheel_speed) reading.wheel_speed_mps = in.wheel_speed_mps;
  reading.brake = static_cast<navigation::BrakeState>(in.brake);
  reading.mode = static_cast<navigation::DriveMode>(in.mode);
  reading.commanded_speed_mps = in.commanded_speed_mps;
  reading.fault_flags = in.fault_flags;
  return reading;
}

void toDds(const std::string& crane_id, const navigation::FixRecord& fix, monorail_RailFix& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.kind = fix.record.accepted ? monorail_FIX_ACCEPTED : monorail_FIX_REJECTED;
  static_cast<void>(copyKey(out.epc, sizeof out.epc, fix.fix.epc, "epc"));
  out.t_ns = fix.fix.t_ns;
  out.applied_t_ns = fix.applied_t_ns;
  out.tag_chainage_m = fix.fix.imu_chainage_m;
  out.navigation_chainage_m = fix.fix.navigation_chainage_m;
  out.sigma_m = fix.fix.sigma_m;
  out.innovation_m = fix.record.innovation(0);
  out.innovation_variance_m2 = fix.record.innovation_covariance(0, 0);
  out.normalised_innovation_squared = fix.record.normalised_innovation_squared;
  out.reads = fix.fix.reads;
  out.reacquired = fix.reacquired;
}

void toDds(const std::string& crane_id, const navigation::RfidEvent& event, monorail_RailFix& out) {
  out = {};
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.kind = event.kind == navigation::RfidEvent::Kind::kMissedTag ? monorail_FIX_MISSED_TAG
                                                                   : monorail_FIX_UNKNOWN_TAG;
  static_cast<void>(copyKey(out.epc, sizeof out.epc, event.epc, "epc"));
  out.t_ns = out.applied_t_ns = event.t_ns;
  out.navigation_chainage_m = event.chainage_m;
}

void toDds(const std::string& crane_id, const navigation::FusedState& state,
           const PoseOrigin& origin, monorail_FusedPose& out) {
  out = {};
  out.run_id = origin.run_id;
  out.sequence_number = origin.sequence_number;
  out.input_t_ns = origin.input_t_ns;
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.t_ns = state.t_ns;
  switch (state.status) {
    case navigation::NavigationStatus::kAligning:
      out.status = monorail_POSE_ALIGNING;
      break;
    case navigation::NavigationStatus::kNavigating:
      out.status = monorail_POSE_NAVIGATING;
      break;
    case navigation::NavigationStatus::kIntegrityLost:
      out.status = monorail_POSE_INTEGRITY_LOST;
      break;
  }
  out.standing_still = state.standing_still;
  out.chainage_m = state.chainage_m;
  out.speed_mps = state.speed_mps;
  out.sigma_chainage_m = state.sigma_chainage_m;
  out.sigma_speed_mps = state.sigma_speed_mps;
  out.protection_level_m = state.protection_level_m;
  out.lat_deg = state.position.lat_rad * 180.0 / M_PI;
  out.lon_deg = state.position.lon_rad * 180.0 / M_PI;
  out.h_m = state.position.h_m;
  copyQuaternion(state.q_nb, out.q_nb);
  // The navigation's enumerations list their values in the IDL's order.
  out.odometer = static_cast<monorail_OdometerStatus>(state.odometer);
  out.brake_applied = state.brake_applied;
}

navigation::Result<navigation::FusedState> fromDds(const monorail_FusedPose& in) {
  const std::string at = whereAt("FusedPose", in.crane_id, sizeof in.crane_id, in.t_ns);
  const double values[] = {
      in.chainage_m,         in.speed_mps, in.sigma_chainage_m, in.sigma_speed_mps,
      in.protection_level_m, in.lat_deg,   in.lon_deg,          in.h_m};
  if (!allFinite(values) || in.sigma_chainage_m < 0.0 || in.sigma_speed_mps < 0.0 ||
      in.protection_level_m < 0.0) {
    return navigation::Error{
        at + "a value is not finite, or a sigma or the protection level is negative"};
  }
  const auto q = unitQuaternion(in.q_nb, at);
  if (!q) return q.error();
  navigation::FusedState state;
  state.t_ns = in.t_ns;
  switch (in.status) {
    case monorail_POSE_ALIGNING:
      state.status = navigation::NavigationStatus::kAligning;
      break;
    case monorail_POSE_NAVIGATING:
      state.status = navigation::NavigationStatus::kNavigating;
      break;
    case monorail_POSE_INTEGRITY_LOST:
      state.status = navigation::NavigationStatus::kIntegrityLost;
      break;
    default:
      return navigation::Error{at + "unknown status " + std::to_string(in.status)};
  }
  state.standing_still = in.standing_still;
  state.chainage_m = in.chainage_m;
  state.speed_mps = in.speed_mps;
  state.sigma_chainage_m = in.sigma_chainage_m;
  state.sigma_speed_mps = in.sigma_speed_mps;
  state.protection_level_m = in.protection_level_m;
  state.position = {in.lat_deg * M_PI / 180.0, in.lon_deg * M_PI / 180.0, in.h_m};
  state.q_nb = q.value();
  if (const std::int32_t odometer = wireValue(in.odometer);
      odometer < monorail_ODOMETER_ABSENT || odometer > monorail_ODOMETER_FAULT_REPORTED) {
    return navigation::Error{at + "unknown odometer status " + std::to_string(odometer)};
  }
  state.odometer = static_cast<navigation::OdometerStatus>(in.odometer);
  state.brake_applied = in.brake_applied;
  return state;
}

navigation::Result<navigation::Success> toDds(const std::string& crane_id,
                                              const navigation::StopTarget& target,
                                              monorail_StopTarget& out) {
  out = {};
  if (auto key = copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"); !key) {
    return key;
  }
  if (auto key = copyKey(out.target_id, sizeof out.target_id, target.id, "target_id"); !key) {
    return key;
  }
  out.chainage_m = target.chainage_m;
  out.tolerance_m = target.tolerance_m;
  return navigation::Success{};
}

navigation::Result<navigation::StopTarget> fromDds(const monorail_StopTarget& in) {
  auto id = keyText(in.target_id, sizeof in.target_id, "target_id");
  if (!id) return navigation::Error{"StopTarget: " + id.error().message};
  const std::string at = "StopTarget '" + id.value() + "': ";
  if (!std::isfinite(in.chainage_m) || !std::isfinite(in.tolerance_m) || in.tolerance_m <= 0.0 ||
      in.tolerance_m > 10.0) {
    return navigation::Error{at + "chainage not finite, or tolerance not in (0, 10] m"};
  }
  return navigation::StopTarget{std::move(id).value(), in.chainage_m, in.tolerance_m};
}

static_assert(static_cast<int>(navigation::StopPhase::kNoPose) == monorail_STOP_NO_POSE,
              "navigation::StopPhase and the IDL's StopPhase list the phases in the same order");

void toDds(const std::string& crane_id, const navigation::StopAdvisory& advisory,
           std::int64_t input_t_ns, monorail_StopAdvisory& out) {
  out = {};
  out.input_t_ns = input_t_ns;
  static_cast<void>(copyKey(out.crane_id, sizeof out.crane_id, crane_id, "crane_id"));
  out.t_ns = advisory.t_ns;
  if (!advisory.target_id.empty()) {
    static_cast<void>(copyKey(out.target_id, sizeof out.target_id, advisory.target_id, "id"));
  }
  out.phase = static_cast<monorail_StopPhase>(advisory.phase);
  out.distance_to_go_m = advisory.distance_to_go_m;
  out.advised_speed_mps = advisory.advised_speed_mps;
  out.confidence = advisory.confidence;
  out.protection_level_m = advisory.protection_level_m;
  out.in_tolerance = advisory.in_tolerance;
  out.has_next_tag = advisory.next_tag_chainage_m.has_value();
  out.next_tag_chainage_m = advisory.next_tag_chainage_m.value_or(0.0);
}

navigation::Result<navigation::StopAdvisory> fromDds(const monorail_StopAdvisory& in) {
  const std::string at = whereAt("StopAdvisory", in.crane_id, sizeof in.crane_id, in.t_ns);
  auto id = keyText(in.target_id, sizeof in.target_id, "target_id");
  if (!id) return navigation::Error{at + id.error().message};
  const double values[] = {in.distance_to_go_m, in.advised_speed_mps, in.confidence,
                           in.protection_level_m, in.next_tag_chainage_m};
  if (!allFinite(values) || std::abs(in.advised_speed_mps) > 10.0 || in.protection_level_m < 0.0) {
    return navigation::Error{
        at + "a value is not finite, the speed out of range or the protection level negative"};
  }
  if (in.phase < monorail_STOP_IDLE || in.phase > monorail_STOP_NO_POSE) {
    return navigation::Error{at + "unknown phase " + std::to_string(in.phase)};
  }
  navigation::StopAdvisory advisory;
  advisory.t_ns = in.t_ns;
  advisory.target_id = std::move(id).value();
  advisory.phase = static_cast<navigation::StopPhase>(in.phase);
  advisory.distance_to_go_m = in.distance_to_go_m;
  advisory.advised_speed_mps = in.advised_speed_mps;
  advisory.confidence = in.confidence;
  advisory.protection_level_m = in.protection_level_m;
  advisory.in_tolerance = in.in_tolerance;
  if (in.has_next_tag) advisory.next_tag_chainage_m = in.next_tag_chainage_m;
  return advisory;
}

}  // namespace monorail::dds
