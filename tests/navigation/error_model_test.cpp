// The error model's Jacobians against numerical differentiation of the real strapdown update
// and of the real measurement functions.
#include "monorail/navigation/error_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <random>

#include "monorail/navigation/rotation.hpp"
#include "monorail/navigation/track_map.hpp"
#include "monorail/simulation/cab_trajectory.hpp"
#include "monorail/simulation/simulation.hpp"

namespace monorail::navigation {
namespace {

using namespace error_state;
constexpr double kDeg = std::numbers::pi / 180.0;

EarthNavState movingState() {
  EarthNavState state;
  state.t_ns = 0;
  state.q_nb = quaternionFromEuler({2.0 * kDeg, -1.5 * kDeg, 35.0 * kDeg});
  state.v_n = {1.6, 1.1, 0.04};
  state.position = {(39.0 + 56.0 / 60.0) * kDeg, (116.0 + 20.0 / 60.0) * kDeg, -1.4};
  return state;
}

TEST(ErrorModel, WithErrorAndErrorBetweenAreInverse) {
  ErrorVector dx = ErrorVector::Zero();
  dx.head<9>() << 1e-4, -2e-4, 3e-4, 0.01, -0.02, 0.005, 0.3, -0.7, 0.2;
  const EarthNavState truth = movingState();
  const ErrorVector back = errorBetween(withError(truth, dx), truth);
  // Second order in dx: attitude (1e-4)^2, position (0.7 m)^2 / R.
  EXPECT_NEAR((back - dx).head<3>().norm(), 0.0, 1e-10);
  EXPECT_NEAR((back - dx).segment<3>(kVelocity).norm(), 0.0, 1e-15);
  EXPECT_NEAR((back - dx).segment<3>(kPosition).norm(), 0.0, 1e-6);
}

/// The rail measurements as the navigator makes them, on a surveyed curving, climbing track:
/// chainage, cross-track and vertical offsets of the position, and the velocity across and up
/// the rail at the chainage of the position.
struct RailMeasurements {
  Eigen::Vector3d offsets;   ///< chainage, cross-track, vertical
  Eigen::Vector2d velocity;  ///< across and up
};

RailMeasurements measureOnRail(const TrackMap& map, const EarthNavState& state) {
  const TrackProjection p = map.project(state.position);
  const Eigen::Matrix3d rail = map.railFrame(p.chainage_m);
  return {{p.chainage_m, p.cross_track_m, p.vertical_m},
          {state.v_n.dot(rail.col(1)), state.v_n.dot(rail.col(2))}};
}

TEST(ErrorModel, RailJacobiansMatchNumericalDifferentiationOfTheRealMeasurements) {
  // GIVEN a surveyed map of a 100 m radius curve on a 2 % climb, vertices every metre, and a
  // navigation state hanging 1.5 m below the rail a quarter of the way along a chord, where
  // the chord's frame (the offsets') and the rail's (the velocity's) differ by 2.5 mrad
  simulation::TrackGeometryConfig config;
  config.initial_heading_rad = 0.7;
  config.segments = {{50, 0, 0.01, 0, 0.02}, {150, 0.01, 0.01, 0.02, 0.02}};
  const simulation::TrackGeometry geometry(config);
  const TrackMap map = TrackMap::build(simulation::surveyTrack(geometry), {}).value();
  EarthNavState truth = movingState();
  truth.position = map.position(120.25, 0.05, -1.5);
  // the frames at the chainage the state projects onto, as the fusion takes them
  const double chainage = map.project(truth.position).chainage_m;
  const Eigen::Matrix3d rail = map.railFrame(chainage);
  const Eigen::Matrix3d chord = map.chordFrame(chainage);
  truth.v_n = 2.0 * rail.col(0) + 0.01 * rail.col(1);
  const MeasurementJacobian<1> along = alongTrackJacobian(chord.col(0));
  const MeasurementJacobian<2> offsets = trackConstraintJacobian(chord.col(1), chord.col(2));
  const MeasurementJacobian<2> velocity =
      railVelocityJacobian(rail, map.railFramePerMetre(chainage), chord.col(0), truth.v_n);
  for (int i = 0; i < kSize; ++i) {
    // WHEN each error component is laid on the state by central differences
    const double eps = i < kVelocity ? 1e-6 : (i < kPosition ? 1e-3 : 1e-2);
    ErrorVector dx = ErrorVector::Zero();
    dx(i) = eps;
    const RailMeasurements plus = measureOnRail(map, withError(truth, dx));
    const RailMeasurements minus = measureOnRail(map, withError(truth, -dx));
    const Eigen::Vector3d d_offsets = (plus.offsets - minus.offsets) / (2.0 * eps);
    const Eigen::Vector2d d_velocity = (plus.velocity - minus.velocity) / (2.0 * eps);
    // THEN the Jacobians' columns match: to 1e-4, the turn of the local level between the
    // map's origin and the state, 100 m away (1.6e-5 rad), and rounding of the projection; the
    // velocity's position columns, the rail frame's turn along the curve (2 m/s times
    // 0.01 /m), to 1e-5, half a thousandth of them
    const bool position = i >= kPosition && i < kPosition + 3;
    EXPECT_NEAR(d_offsets(0), along(0, i), 1e-4) << "chainage, column " << i;
    EXPECT_NEAR((d_offsets.tail<2>() - offsets.col(i)).norm(), 0.0, 1e-4) << "offsets, " << i;
    EXPECT_NEAR((d_velocity - velocity.col(i)).norm(), 0.0, position ? 1e-5 : 1e-9)
        << "velocity, " << i;
  }
}

TEST(ErrorModel, TheOffsetsMissWhatACurveMakesOfAnErrorAlongIt) {
  // GIVEN a surveyed 100 m radius curve and solutions on its rail off along it by ds, normal
  // with a sigma of 2 m (a tactical MEMS unit between tags)
  simulation::TrackGeometryConfig config;
  config.segments = {{400, 0.01, 0.01, 0, 0}};
  const TrackMap map =
      TrackMap::build(simulation::surveyTrack(simulation::TrackGeometry(config)), {}).value();
  constexpr double kSigma_m = 2.0;
  std::mt19937_64 random(7);
  std::normal_distribution<double> along(0.0, kSigma_m);
  // WHEN the linear model reads each one's error dp = r(s + ds) - r(s) across the rail there
  // (dp in the local level at s; the map's frame is that of its first vertex, 200 m back,
  // 3e-5 rad away)
  double sum_of_squares = 0.0;
  constexpr int kDraws = 20000;
  const double s = 200.0;
  const Eigen::Matrix3d rail = map.railFrame(s);
  const LocalFrame here(map.position(s));
  for (int i = 0; i < kDraws; ++i) {
    const double across = rail.col(1).dot(here.enu(map.position(s + along(random))));
    sum_of_squares += across * across;
  }
  // THEN its mean square is the allowance's across, to three times the draws' spread
  // (sqrt(96 / 9 / n), 2.3 %); the chords' own sagitta (1.25 mm on 1 m chords) adds about
  // 3 % to the draws' mean square
  const Eigen::Matrix2d allowance =
      curveOffsetsMeanSquare_m2(map.curvature_per_m(s), kSigma_m * kSigma_m);
  EXPECT_NEAR(sum_of_squares / kDraws / allowance(0, 0), 1.0, 0.07);
  // ... and nothing up on a level curve but the Earth's curve in the map's frame (1.6e-7 1/m)
  EXPECT_LT(allowance(1, 1), 1e-12);
}

TEST(ErrorModel, TransitionMatchesTheStrapdownOnAVibratingCurvedRun) {
  // GIVEN the truth of a climbing curve at 2 m/s with the cab's vibration, and its exact
  // increments over one 40 ms update
  simulation::TrackGeometryConfig track;
  track.segments = {{400.0, 0.01, 0.01, 0.02, 0.02}};
  const simulation::TrackGeometry geometry(track);
  simulation::SpeedProfileConfig motion;
  motion.start_dwell_s = 0.0;
  const simulation::SpeedProfile profile(motion);
  const simulation::CraneParameters crane;
  const simulation::TrackIrregularity vertical(simulation::defaultVerticalTrack(), 500.0, 1);
  const simulation::TrackIrregularity lateral(simulation::defaultLateralTrack(), 500.0, 2);
  const simulation::CabVibration vibration(crane, vertical, lateral, profile, 30.0);
  const simulation::CabTrajectory trajectory(geometry, profile, &vibration, 1.5, crane.wheelbase_m);
  const simulation::ImuSynthesizer imu(trajectory);
  const std::int64_t t0 = 20'000'000'000;  // cruising
  const EarthNavState truth0 = trajectory.truth(t0);
  std::array<Eigen::Vector3d, 4> dtheta;
  std::array<Eigen::Vector3d, 4> dv;
  for (int i = 0; i < 4; ++i) {
    const ImuSample sample = imu.sample(t0 + i * 10'000'000, t0 + (i + 1) * 10'000'000);
    dtheta[i] = sample.dtheta_b;
    dv[i] = sample.dv_b;
  }
  constexpr double kDt = 0.04;
  const auto propagate = [&](const EarthNavState& start, const ErrorVector& dx) {
    // The navigation's increments carry the residual biases of dx.
    std::array<Eigen::Vector3d, 4> dtheta_nav = dtheta;
    std::array<Eigen::Vector3d, 4> dv_nav = dv;
    for (int i = 0; i < 4; ++i) {
      dtheta_nav[i] += dx.segment<3>(kGyroBias) * 0.01;
      dv_nav[i] += dx.segment<3>(kAccelBias) * 0.01;
    }
    return propagateEarth(start, compensate<double>(dtheta_nav, dv_nav), t0 + 40'000'000);
  };
  const EarthNavState truth1 = propagate(truth0, ErrorVector::Zero());
  const Eigen::Vector3d f_n =
      truth0.q_nb * (compensate<double>(dtheta, dv).velocityIncrement() / kDt);
  const ErrorMatrix f_dt = errorDynamics(truth0, f_n) * kDt;
  const ErrorMatrix transition = ErrorMatrix::Identity() + f_dt + 0.5 * f_dt * f_dt;
  // WHEN each error component is laid on the start alone
  const std::array<double, kSize> size{1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2, 1.0, 1.0,
                                       1.0,  1e-5, 1e-5, 1e-5, 1e-3, 1e-3, 1e-3};
  for (int i = 0; i < kSize; ++i) {
    ErrorVector dx0 = ErrorVector::Zero();
    dx0(i) = size[i];
    const ErrorVector actual = errorBetween(propagate(withError(truth0, dx0), dx0), truth1);
    ErrorVector predicted = transition * dx0;
    predicted.tail<6>().setZero();  // biases are not part of errorBetween
    // THEN the strapdown's error after the update matches the transition to 5 % of the change
    // it makes: the transition holds the update's mean specific force, while under vibration
    // it changes by about 1 m/s^2 within the 40 ms, which the gyro-bias columns feel at 2 to 3 %
    // (measured 2.2 %); and to 2e-8 absolute for what the model leaves out, gravity and Earth
    // rate changing with latitude (1.5e-7 m/s^2 per metre: 1.4e-8 after 40 ms from a 1 m error)
    const double scale = 0.05 * (predicted - dx0).head<9>().norm() + 2e-8;
    EXPECT_NEAR((actual - predicted).head<9>().norm(), 0.0, scale) << "component " << i;
  }
}

TEST(ErrorModel, PositionMeasurementsSeeThePositionAlongTheirAxes) {
  const Eigen::Vector3d tangent = Eigen::Vector3d(0.6, 0.8, 0.0);
  const MeasurementJacobian<1> along = alongTrackJacobian(tangent);
  ErrorVector dx = ErrorVector::Zero();
  dx.segment<3>(kPosition) << 1.0, 2.0, 3.0;
  EXPECT_DOUBLE_EQ((along * dx)(0), 0.6 + 1.6);
  const MeasurementJacobian<2> rail =
      trackConstraintJacobian(Eigen::Vector3d(-0.8, 0.6, 0.0), Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ((rail * dx)(0), -0.8 + 1.2);
  EXPECT_DOUBLE_EQ((rail * dx)(1), 3.0);
  dx.segment<3>(kVelocity) << 0.1, 0.2, 0.3;
  EXPECT_EQ(zeroVelocityJacobian() * dx, Eigen::Vector3d(0.1, 0.2, 0.3));
}

}  // namespace
}  // namespace monorail::navigation
