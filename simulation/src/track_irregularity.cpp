#include "monorail/simulation/track_irregularity.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "monorail/navigation/rotation.hpp"
#include "monorail/navigation/validation.hpp"
#include "monorail/simulation/imu_error_model.hpp"

namespace monorail::simulation {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

double roughnessCoefficient_m3(int level) {
  return 16e-6 * std::pow(4.0, level - 1);
}

TrackIrregularityConfig defaultVerticalTrack() {
  TrackIrregularityConfig config;
  config.cutoff_frequency_per_m = 0.05;
  return config;
}

TrackIrregularityConfig defaultLateralTrack() {
  TrackIrregularityConfig config = defaultVerticalTrack();
  config.roughness_level = 3;
  config.joint_depth_m = 0.001;
  config.suspension_sag_m = 0.0;
  return config;
}

navigation::Result<navigation::Success> validate(const TrackIrregularityConfig& c) {
  if (c.roughness_level < 1 || c.roughness_level > 8) {
    return navigation::Error{"roughness_level: expected a level of Table 2, 1..8, got " +
                             std::to_string(c.roughness_level)};
  }
  for (const auto& check : {
           navigation::requireInRange("reference_frequency_per_m", c.reference_frequency_per_m,
                                      1e-3, 10.0),
           navigation::requireInRange("cutoff_frequency_per_m", c.cutoff_frequency_per_m, 1e-4,
                                      1.0),
           navigation::requireInRange("grid_step_m", c.grid_step_m, 1e-3, 0.5),
           navigation::requireInRange("beam_length_m", c.beam_length_m, 0.5, 50.0),
           navigation::requireInRange("joint_depth_m", c.joint_depth_m, 0.0, 0.05),
           navigation::requireInRange("joint_width_m", c.joint_width_m, 1e-3, 1.0),
           navigation::requireInRange("suspension_spacing_m", c.suspension_spacing_m, 0.5, 50.0),
           navigation::requireInRange("suspension_sag_m", c.suspension_sag_m, 0.0, 0.1),
       }) {
    if (!check) return check;
  }
  return navigation::Success{};
}

TrackIrregularity::TrackIrregularity(const TrackIrregularityConfig& config, double length_m,
                                     std::uint64_t seed)
    : config_(config) {
  // Exact discretisation of the spatial first-order filter (an Ornstein-Uhlenbeck process):
  // z_{k+1} = e^{-a h} z_k + sqrt(var (1 - e^{-2 a h})) xi, started in its stationary law.
  // The noise intensity is set so that the one-sided spectrum at n0 is Gq(n0), as ISO 8608 and
  // GB/T 7031 define it: b = 2 pi n0 sqrt(Gq / 2). The textbook time form of Eq. 8 with white
  // noise of unit two-sided density gives twice that spectrum (measured: 2.00 at n0, n00 and
  // 3 n00 before this factor).
  const double a = kTwoPi * config.cutoff_frequency_per_m;
  const double b = kTwoPi * config.reference_frequency_per_m *
                   std::sqrt(0.5 * roughnessCoefficient_m3(config.roughness_level));
  const double stationary_variance = b * b / (2.0 * a);
  const double h = config.grid_step_m;
  const double decay = std::exp(-a * h);
  const double step_sigma = std::sqrt(stationary_variance * (1.0 - decay * decay));
  GaussianSource gaussian(seed);
  const auto points = static_cast<std::size_t>(std::ceil(length_m / h)) + 2;
  profile_m_.resize(points);
  profile_m_[0] = std::sqrt(stationary_variance) * gaussian.next();
  for (std::size_t k = 1; k < points; ++k) {
    profile_m_[k] = decay * profile_m_[k - 1] + step_sigma * gaussian.next();
  }
}

double TrackIrregularity::randomHeight_m(double s_m) const {
  const double position = s_m / config_.grid_step_m;
  if (!(position >= 0.0) || position >= static_cast<double>(profile_m_.size() - 1)) {
    return 0.0;
  }
  const auto k = static_cast<std::size_t>(position);
  const double fraction = position - static_cast<double>(k);
  return profile_m_[k] + fraction * (profile_m_[k + 1] - profile_m_[k]);
}

TrackIrregularity::Profile TrackIrregularity::structural(double s_m) const {
  // Sag between chains: 0 at a chain, -sag mid-span.
  const double span_phase = kTwoPi * s_m / config_.suspension_spacing_m;
  const double sag = -0.5 * config_.suspension_sag_m * (1.0 - std::cos(span_phase));
  const double sag_slope = -0.5 * config_.suspension_sag_m * std::sin(span_phase) * kTwoPi /
                           config_.suspension_spacing_m;
  // V-gap: a triangular dip centred on each joint.
  const double offset = navigation::remainderNearest(s_m, config_.beam_length_m);
  const double from_joint = std::abs(offset);
  const double half_width = 0.5 * config_.joint_width_m;
  const bool in_gap = from_joint < half_width;
  const double joint = in_gap ? -config_.joint_depth_m * (1.0 - from_joint / half_width) : 0.0;
  const double joint_slope =
      in_gap ? std::copysign(config_.joint_depth_m / half_width, offset) : 0.0;
  return {sag + joint, sag_slope + joint_slope};
}

double TrackIrregularity::randomSlope(double s_m) const {
  const double position = s_m / config_.grid_step_m;
  if (!(position >= 0.0 && position < static_cast<double>(profile_m_.size() - 1))) return 0.0;
  const auto k = static_cast<std::size_t>(position);
  return (profile_m_[k + 1] - profile_m_[k]) / config_.grid_step_m;
}

TrackIrregularity::Profile TrackIrregularity::profile(double s_m) const {
  const Profile structure = structural(s_m);
  return {randomHeight_m(s_m) + structure.height_m, randomSlope(s_m) + structure.slope};
}

double TrackIrregularity::height_m(double s_m) const {
  return profile(s_m).height_m;
}

double TrackIrregularity::slope(double s_m) const {
  return profile(s_m).slope;
}

}  // namespace monorail::simulation
