// The fusion's judgement of standing still, on exact strapdown updates of a crane that creeps,
// brakes steadily and stands: a quiet cab (no vibration) shows only the sensor's noise while it
// brakes, so the IMU's spread alone cannot tell the last centimetres of a stop from standing.
#include "monorail/navigation/track_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "monorail/navigation/earth.hpp"
#include "straight_track.hpp"

namespace monorail::navigation {
namespace {

using namespace error_state;

constexpr std::int64_t kPeriod_ns = 10'000'000;  // 100 Hz
constexpr double kHang_m = 1.5;

/// A straight 200 m rail with one tag, far from where the crane stops.
TrackMap straightMap() {
  return straightTrack(200.0, {{"E2800000000000000000000A", 150.0, 0.01}});
}

/// What a stationary alignment leaves: the IMU's axes on the rail's, fibre-optic uncertainties.
AlignmentResult alignedAt(const TrackMap& map, double chainage_m) {
  AlignmentResult aligned;
  aligned.state.q_nb = Eigen::Quaterniond(map.railFrame(chainage_m));
  aligned.state.position = map.position(chainage_m, 0.0, -kHang_m);
  Eigen::Matrix<double, kSize, 1> sigma;
  sigma << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(1e-3),
      Eigen::Vector3d::Constant(1e-2), Eigen::Vector3d::Constant(4.8e-8),
      Eigen::Vector3d::Constant(2.9e-4);
  aligned.covariance = sigma.array().square().matrix().asDiagonal();
  return aligned;
}

/// The crane's exact motion: creeping at 0.1 m/s for 1 s, braking at 0.1 m/s^2 to a stand.
constexpr double kCreep_mps = 0.1;
constexpr double kBraking_mps2 = 0.1;
constexpr double kBrakeAt_s = 1.0;
constexpr double kStandAt_s = kBrakeAt_s + kCreep_mps / kBraking_mps2;
struct Motion {
  double chainage_m;
  double speed_mps;
  double acceleration_mps2;
};
Motion motionAt(double start_m, double t_s) {
  if (t_s < kBrakeAt_s) return {start_m + kCreep_mps * t_s, kCreep_mps, 0.0};
  const double braking_s = std::min(t_s, kStandAt_s) - kBrakeAt_s;
  const double chainage = start_m + kCreep_mps * kBrakeAt_s + kCreep_mps * braking_s -
                          0.5 * kBraking_mps2 * braking_s * braking_s;
  if (t_s >= kStandAt_s) return {chainage, 0.0, 0.0};
  return {chainage, kCreep_mps - kBraking_mps2 * braking_s, -kBraking_mps2};
}

InertialUpdate updateAt(const TrackMap& map, double start_m, std::int64_t t_ns) {
  const Motion motion = motionAt(start_m, secondsFromNanoseconds(t_ns));
  const Eigen::Vector3d tangent = map.tangent(motion.chainage_m);
  InertialUpdate update;
  update.state.t_ns = t_ns;
  update.state.q_nb = Eigen::Quaterniond(map.railFrame(motion.chainage_m));
  update.state.position = map.position(motion.chainage_m, 0.0, -kHang_m);
  update.state.v_n = motion.speed_mps * tangent;
  const Eigen::Vector3d g_n = earthQuantities(update.state.position, update.state.v_n).g_n;
  update.f_n = motion.acceleration_mps2 * tangent - g_n;
  update.dt_s = secondsFromNanoseconds(kPeriod_ns);
  update.stillness = 1.0;  // the spread of a quiet IMU, moving or not
  update.input_t_ns = t_ns;
  return update;
}

TEST(TrackFusion, AQuietCabBrakingToAStopIsNotTakenForStandingStill) {
  // GIVEN the fusion started on a straight rail, the cab quiet, creeping then braking steadily
  const TrackMap map = straightMap();
  TrackNavigatorConfig config;
  config.hang_m = kHang_m;
  TrackFusion fusion(map, config);
  constexpr double kStart_m = 20.0;
  fusion.start(alignedAt(map, kStart_m), kPeriod_ns, kStart_m, 0.05);
  // WHEN the updates come until it has stood for 2 s
  int moving_judged_still = 0;
  int standing_updates = 0;
  int standing_judged_still = 0;
  for (std::int64_t t_ns = kPeriod_ns; t_ns <= 4'000'000'000; t_ns += kPeriod_ns) {
    fusion.update(updateAt(map, kStart_m, t_ns));
    const bool moving = motionAt(kStart_m, secondsFromNanoseconds(t_ns)).speed_mps > 0.0;
    if (moving && fusion.latest().standing_still) ++moving_judged_still;
    // A window after the stand, braking has left it.
    if (secondsFromNanoseconds(t_ns) > kStandAt_s + config.still_window_s) {
      ++standing_updates;
      if (fusion.latest().standing_still) ++standing_judged_still;
    }
  }
  // THEN it is never judged still while it moves, below the still speed too, and always once
  // it stands
  EXPECT_EQ(moving_judged_still, 0);
  EXPECT_GT(standing_updates, 100);
  EXPECT_EQ(standing_judged_still, standing_updates);
}

}  // namespace
}  // namespace monorail::navigation
