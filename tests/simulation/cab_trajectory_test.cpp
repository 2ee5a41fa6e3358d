#include "monorail/simulation/cab_trajectory.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace monorail::simulation {
namespace {

TEST(SpeedProfile, PhasesJoinWithContinuousSpeedAndAcceleration) {
  const SpeedProfileConfig config;
  const SpeedProfile profile(config);
  // Boundaries: end of the dwell, of the acceleration, of the cruise, of the braking.
  const double accelerate = 2.0 * config.cruise_speed_mps / config.peak_acceleration_mps2;
  const double cruise_end = config.start_dwell_s + accelerate + config.cruise_distance_m / 2.0;
  const double brake = 2.0 * config.cruise_speed_mps / config.peak_deceleration_mps2;
  for (const double t :
       {config.start_dwell_s, config.start_dwell_s + accelerate, cruise_end, cruise_end + brake}) {
    const navigation::Jet before = profile.chainage(t - 1e-9);
    const navigation::Jet after = profile.chainage(t + 1e-9);
    EXPECT_NEAR(before.value, after.value, 1e-8) << t;
    EXPECT_NEAR(before.first, after.first, 1e-8) << t;
    EXPECT_NEAR(before.second, after.second, 1e-7) << t;
  }
  EXPECT_DOUBLE_EQ(profile.chainage(config.start_dwell_s + accelerate + 1.0).first, 2.0);
  // Distance: half the speed over each ramp plus the cruise.
  EXPECT_NEAR(profile.end_chainage_m(),
              config.start_chainage_m + accelerate + config.cruise_distance_m + brake, 1e-9);
  EXPECT_EQ(profile.chainage(profile.duration_s() + 5.0).first, 0.0);
}

TEST(TrackGeometry, AFullCircleClosesAndAGradeRises) {
  TrackGeometryConfig circle;
  const double radius = 20.0;
  circle.segments = {{2.0 * std::numbers::pi * radius, 1.0 / radius, 1.0 / radius, 0.0, 0.0}};
  const TrackGeometry ring(circle);
  EXPECT_NEAR(ring.position_a(ring.length_m()).norm(), 0.0, 1e-9);
  // Half way round, the diameter away.
  EXPECT_NEAR(ring.position_a(std::numbers::pi * radius).norm(), 2.0 * radius, 1e-9);

  TrackGeometryConfig ramp;
  ramp.initial_heading_rad = 0.5;
  ramp.segments = {{100.0, 0.0, 0.0, 0.1, 0.1}};
  const TrackGeometry slope(ramp);
  const Eigen::Vector3d end = slope.position_a(100.0);
  EXPECT_NEAR(end.z(), 100.0 * std::sin(std::atan(0.1)), 1e-9);
  EXPECT_NEAR(std::atan2(end.y(), end.x()), 0.5, 1e-12);
}

TEST(TrackGeometry, GeodeticOfTheAnchorIsTheAnchorAndDistancesAreKept) {
  const TrackGeometry track{TrackGeometryConfig{}};
  const navigation::Geodetic at_anchor = track.geodetic(Eigen::Vector3d::Zero());
  EXPECT_NEAR(at_anchor.lat_rad, track.anchor().lat_rad, 1e-14);
  EXPECT_NEAR(at_anchor.lon_rad, track.anchor().lon_rad, 1e-14);
  EXPECT_NEAR(at_anchor.h_m, 0.0, 1e-8);
  // 1 km east along the anchor's tangent plane rises above the curved ellipsoid by d^2 / 2R.
  const navigation::Geodetic east = track.geodetic({1000.0, 0.0, 0.0});
  EXPECT_NEAR(east.h_m,
              1000.0 * 1000.0 / (2.0 * navigation::primeVerticalRadius_m(at_anchor.lat_rad)), 1e-3);
}

/// A track with a transition, a curve, grades and vertical curves, where segment ends change
/// every rate at least once.
TrackGeometryConfig windingTrack() {
  TrackGeometryConfig config;
  config.initial_heading_rad = 0.3;
  config.segments = {{60, 0, 0, 0, 0.02},
                     {40, 0, 0.02, 0.02, 0.02},
                     {60, 0.02, 0.02, 0.02, -0.03},
                     {120, 0.02, 0, -0.03, 0}};
  return config;
}

TEST(CabVibration, AskedBeforeTheKnotsItLetGoOfItSaysSo) {
  // GIVEN a crane's vibration integrated 2 s on, then read on from 1 s only
  SpeedProfileConfig profile_config;
  const SpeedProfile profile(profile_config);
  const CraneParameters crane;
  const TrackIrregularity vertical(defaultVerticalTrack(), 400.0, 1);
  const TrackIrregularity lateral(defaultLateralTrack(), 400.0, 2);
  CabVibration vibration(crane, vertical, lateral, profile, 2.0);
  const navigation::Jet kept = vibration.coordinate(CraneState::kCabHeave, 1.0);
  vibration.forgetBefore(1.0);
  // THEN from 1 s on it reads as before, and before it the error names the time
  EXPECT_EQ(vibration.coordinate(CraneState::kCabHeave, 1.0).value, kept.value);
  try {
    vibration.coordinate(CraneState::kCabHeave, 0.5);
    FAIL() << "read a knot it let go of";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("t = 0.5"), std::string::npos) << e.what();
  }
}

TEST(CabTrajectory, RatesAreTheDerivativesOfPositionAndAttitude) {
  const TrackGeometry geometry(windingTrack());
  SpeedProfileConfig profile_config;
  profile_config.cruise_distance_m = 220.0;
  const SpeedProfile profile(profile_config);
  const CraneParameters crane;
  const TrackIrregularity vertical(defaultVerticalTrack(), 400.0, 1);
  const TrackIrregularity lateral(defaultLateralTrack(), 400.0, 2);
  const CabVibration vibration(crane, vertical, lateral, profile, 60.0);
  const CabTrajectory trajectory(geometry, profile, &vibration, 1.5, crane.wheelbase_m);
  // Central differences over 1 us inside a vibration knot interval: truncation ~ (1e-6)^2
  // times the third derivative, rounding ~ 1e-16 / 1e-6.
  constexpr double h = 1e-6;
  for (const double t : {15.0003, 31.4159, 44.2718}) {
    const CabKinematics k = trajectory.at(t);
    const CabKinematics before = trajectory.at(t - h);
    const CabKinematics after = trajectory.at(t + h);
    EXPECT_NEAR(((after.p_a - before.p_a) / (2 * h) - k.v_a).norm(), 0.0, 1e-7) << t;
    EXPECT_NEAR(((after.v_a - before.v_a) / (2 * h) - k.a_a).norm(), 0.0, 1e-5) << t;
    const Eigen::Matrix3d rate_skew = k.c_ab.transpose() * (after.c_ab - before.c_ab) / (2 * h);
    const Eigen::Vector3d omega(rate_skew(2, 1), rate_skew(0, 2), rate_skew(1, 0));
    EXPECT_NEAR((omega - k.omega_ab_b).norm(), 0.0, 1e-7) << t;
  }
}

struct ConsistencyResult {
  double max_position_error_m = 0.0;
  double max_attitude_error_rad = 0.0;
};

ConsistencyResult navigatePerfectImu(bool with_vibration, int rate_hz, int subsamples) {
  const TrackGeometry geometry(windingTrack());
  SpeedProfileConfig profile_config;
  profile_config.cruise_distance_m = 220.0;  // 151 s in all
  const SpeedProfile profile(profile_config);
  const CraneParameters crane;
  const TrackIrregularity vertical(defaultVerticalTrack(), 400.0, 1);
  const TrackIrregularity lateral(defaultLateralTrack(), 400.0, 2);
  const CabVibration vibration(crane, vertical, lateral, profile, profile.duration_s() + 1.0);
  const CabTrajectory trajectory(geometry, profile, with_vibration ? &vibration : nullptr, 1.5,
                                 crane.wheelbase_m);
  const ImuSynthesizer imu(trajectory);
  const std::int64_t period_ns = 1'000'000'000 / rate_hz;
  navigation::Strapdown<navigation::EarthFrame> strapdown(subsamples, trajectory.truth(0));
  ConsistencyResult result;
  const auto samples = static_cast<std::int64_t>(profile.duration_s() * rate_hz);
  for (std::int64_t k = 0; k < samples; ++k) {
    const auto update = strapdown.push(imu.sample(k * period_ns, (k + 1) * period_ns));
    if (!update) continue;
    const navigation::EarthNavState truth = trajectory.truth(update->state.t_ns);
    const double north = (update->state.position.lat_rad - truth.position.lat_rad) *
                         navigation::meridianRadius_m(truth.position.lat_rad);
    const double east = (update->state.position.lon_rad - truth.position.lon_rad) *
                        navigation::primeVerticalRadius_m(truth.position.lat_rad) *
                        std::cos(truth.position.lat_rad);
    const double up = update->state.position.h_m - truth.position.h_m;
    result.max_position_error_m =
        std::max(result.max_position_error_m, std::sqrt(north * north + east * east + up * up));
    result.max_attitude_error_rad =
        std::max(result.max_attitude_error_rad, update->state.q_nb.angularDistance(truth.q_nb));
  }
  return result;
}

TEST(ImuSynthesizer, PerfectSensorsReproduceTheTruthOverTheWholeRun) {
  // GIVEN a winding, climbing track, a start-cruise-brake run of 151 s, a perfect IMU at 100 Hz
  // WHEN the strapdown (N = 4) navigates from the true initial state
  const ConsistencyResult result = navigatePerfectImu(false, 100, 4);
  // THEN it stays within 1 mm and 1e-6 rad of the truth all the way (measured 0.28 mm and
  // 5.6e-11 rad: what is left is the strapdown's own discretisation)
  EXPECT_LT(result.max_position_error_m, 1e-3);
  EXPECT_LT(result.max_attitude_error_rad, 1e-6);
}

TEST(ImuSynthesizer, PerfectSensorsReproduceTheVibratingTruthAtHighRate) {
  // With the cab's vibration (5 m/s^2 RMS) the strapdown's own errors grow as rate^-2 (measured
  // 0.60 m at 100 Hz, 0.14 m at 200 Hz, 5.6 mm at 1 kHz); at 5 kHz they fall below the bound
  // (0.23 mm, 1.7e-11 rad), which shows the increments themselves are exact.
  const ConsistencyResult result = navigatePerfectImu(true, 5000, 4);
  EXPECT_LT(result.max_position_error_m, 1e-3);
  EXPECT_LT(result.max_attitude_error_rad, 1e-6);
}

}  // namespace
}  // namespace monorail::simulation

namespace monorail::simulation {
namespace {

TEST(CompensationReference, ConingResidualOfTheTwoSampleAlgorithmMatchesTheClosedForm) {
  // GIVEN a standing cab coning at 2 Hz with a 0.01 rad half-angle, a perfect IMU at 100 Hz
  const TrackGeometry geometry{TrackGeometryConfig{}};
  SpeedProfileConfig still;
  still.start_dwell_s = 100.0;
  const SpeedProfile profile(still);
  const double w = 2.0 * std::numbers::pi * 2.0;
  const CabTrajectory trajectory(geometry, profile, nullptr, 1.5, 1.2, ConingOverlay{0.01, w});
  const ImuSynthesizer imu(trajectory);
  const CompensationReference reference(trajectory, imu);
  // WHEN the two-sample algorithm compensates whole cone periods of updates (T = 20 ms)
  constexpr std::int64_t kSample_ns = 10'000'000;
  double mean_z_error = 0.0;
  constexpr int kUpdates = 100;  // 2 s, four cone periods
  for (int k = 0; k < kUpdates; ++k) {
    const std::array<Eigen::Vector3d, 2> dtheta{
        imu.sample(2 * k * kSample_ns, (2 * k + 1) * kSample_ns).dtheta_b,
        imu.sample((2 * k + 1) * kSample_ns, (2 * k + 2) * kSample_ns).dtheta_b};
    const std::array<Eigen::Vector3d, 2> dv{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    const auto out = navigation::compensate<double>(dtheta, dv);
    const Eigen::Vector3d exact =
        reference.rotationVector(2 * k * kSample_ns, (2 * k + 2) * kSample_ns);
    mean_z_error += (exact - out.rotationVector()).z() / kUpdates;
  }
  // THEN the residual about the cone axis is a^2 W (WT)^4 / 960 per second (2 %: the next
  // term, and the Earth rate's cross terms at 1e-5 of W)
  const double wt = w * 0.02;
  const double predicted_per_update = 0.01 * 0.01 * w * std::pow(wt, 4) / 960.0 * 0.02;
  EXPECT_NEAR(mean_z_error / predicted_per_update, 1.0, 0.02);
}

}  // namespace
}  // namespace monorail::simulation
