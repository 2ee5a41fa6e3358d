// The fusion on exact strapdown updates: its judgement of standing still (a quiet cab braking
// steadily to a stand, a cab swinging below a standing crane, and a quiet cab setting off to
// creep at the slowest speed that must never be taken for standing), and a tag's pass across
// a correction.
#include "monorail/navigation/track_fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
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

/// An exact strapdown update at t_ns: the IMU at `position`, turned by `q_nb`, moving at `v_n`
/// with acceleration `a_n`.
InertialUpdate exactUpdate(std::int64_t t_ns, const Geodetic& position,
                           const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& v_n,
                           const Eigen::Vector3d& a_n) {
  InertialUpdate update;
  update.state.t_ns = t_ns;
  update.state.q_nb = q_nb;
  update.state.position = position;
  update.state.v_n = v_n;
  update.f_n = a_n - earthQuantities(position, v_n).g_n;
  update.dt_s = secondsFromNanoseconds(kPeriod_ns);
  update.input_t_ns = t_ns;
  return update;
}

/// The update of a quiet cab in `motion` along the rail.
InertialUpdate alongRailUpdate(const TrackMap& map, const Motion& motion, std::int64_t t_ns) {
  const Eigen::Vector3d tangent = map.tangent(motion.chainage_m);
  return exactUpdate(t_ns, map.position(motion.chainage_m, 0.0, -kHang_m),
                     Eigen::Quaterniond(map.railFrame(motion.chainage_m)),
                     motion.speed_mps * tangent, motion.acceleration_mps2 * tangent);
}

TEST(TrackFusion, AQuietCabBrakingToAStopIsNotTakenForStandingStill) {
  // GIVEN the fusion started on a straight rail, the cab quiet, creeping then braking steadily
  const TrackMap map = straightMap();
  TrackNavigatorConfig config;
  config.hang_m = kHang_m;
  TrackFusion fusion(map, config);
  constexpr double kStart_m = 20.0;
  fusion.start(alignedAt(map, kStart_m), kStart_m, 0.05);
  // WHEN the updates come until it has stood for 2 s
  int moving_judged_still = 0;
  int standing_updates = 0;
  int standing_judged_still = 0;
  for (std::int64_t t_ns = kPeriod_ns; t_ns <= 4'000'000'000; t_ns += kPeriod_ns) {
    fusion.update(alongRailUpdate(map, motionAt(kStart_m, secondsFromNanoseconds(t_ns)), t_ns));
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

/// The update of a standing crane whose cab swings about the rail at `chainage_m`, a pendulum
/// hang_m long rolling by `amplitude_rad` with `period_s`: the IMU moves across and up on its
/// arc, never along the rail.
InertialUpdate swingingUpdate(const TrackMap& map, double chainage_m, std::int64_t t_ns,
                              double amplitude_rad, double period_s) {
  const double w = 2.0 * std::numbers::pi / period_s;
  const double t_s = secondsFromNanoseconds(t_ns);
  const double roll = amplitude_rad * std::sin(w * t_s);
  const double rate = amplitude_rad * w * std::cos(w * t_s);
  const double acceleration = -amplitude_rad * w * w * std::sin(w * t_s);
  const Eigen::Matrix3d rail = map.railFrame(chainage_m);
  // On the arc (left, up) = hang (sin roll, -cos roll), and its derivatives.
  const Eigen::Vector3d left = rail.col(1);
  const Eigen::Vector3d up = rail.col(2);
  return exactUpdate(
      t_ns, map.position(chainage_m, kHang_m * std::sin(roll), -kHang_m * std::cos(roll)),
      Eigen::Quaterniond(rail * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).matrix()),
      kHang_m * rate * (std::cos(roll) * left + std::sin(roll) * up),
      kHang_m * (acceleration * (std::cos(roll) * left + std::sin(roll) * up) +
                 rate * rate * (-std::sin(roll) * left + std::cos(roll) * up)));
}

TEST(TrackFusion, ASwingingCabBelowAStandingCraneIsHeldWhereItStands) {
  // GIVEN the fusion started standing, the cab swinging 0.6 degrees in roll with a 3 s period
  const TrackMap map = straightMap();
  TrackNavigatorConfig config;
  config.hang_m = kHang_m;
  TrackFusion fusion(map, config);
  constexpr double kStand_m = 40.0;
  fusion.start(alignedAt(map, kStand_m), kStand_m, 0.05);
  const double sigma_at_start = fusion.latest().sigma_chainage_m;
  // WHEN it stands 300 s
  constexpr double kAmplitude_rad = 0.6 * std::numbers::pi / 180.0;
  int judged_moving = 0;
  double moved = 0.0;
  for (std::int64_t t_ns = kPeriod_ns; t_ns <= 300'000'000'000; t_ns += kPeriod_ns) {
    fusion.update(swingingUpdate(map, kStand_m, t_ns, kAmplitude_rad, 3.0));
    if (secondsFromNanoseconds(t_ns) <= config.still_window_s) continue;
    judged_moving += fusion.latest().standing_still ? 0 : 1;
    moved = std::max(moved, std::abs(fusion.latest().chainage_m - kStand_m));
  }
  // THEN once its window is full it is always standing: the chainage moves less than 1 cm and
  // the sigma does not grow by 1 cm
  EXPECT_EQ(judged_moving, 0);
  EXPECT_LT(moved, 0.01);
  EXPECT_LT(fusion.latest().sigma_chainage_m - sigma_at_start, 0.01);
}

TEST(TrackFusion, AQuietCabSettingOffToCreepAtTwoCentimetresPerSecondIsNeverTakenForStanding) {
  // GIVEN the fusion started standing, held for 10 s, then the quiet cab sets off gently
  // (0.05 m/s^2) to creep at 2 cm/s, the slowest_creep_mps, for 300 s
  const TrackMap map = straightMap();
  TrackNavigatorConfig config;
  config.hang_m = kHang_m;
  ASSERT_EQ(config.slowest_creep_mps, 0.02);
  TrackFusion fusion(map, config);
  constexpr double kStand_m = 40.0;
  fusion.start(alignedAt(map, kStand_m), kStand_m, 0.05);
  constexpr double kSetOff_s = 10.0;
  constexpr double kRamp_mps2 = 0.05;
  constexpr double kCreepFrom_s = kSetOff_s + 0.02 / kRamp_mps2;
  const auto motion = [&](double t_s) -> Motion {
    if (t_s <= kSetOff_s) return {kStand_m, 0.0, 0.0};
    if (t_s <= kCreepFrom_s) {
      const double into = t_s - kSetOff_s;
      return {kStand_m + 0.5 * kRamp_mps2 * into * into, kRamp_mps2 * into, kRamp_mps2};
    }
    const double ramp_m =
        0.5 * kRamp_mps2 * (kCreepFrom_s - kSetOff_s) * (kCreepFrom_s - kSetOff_s);
    return {kStand_m + ramp_m + 0.02 * (t_s - kCreepFrom_s), 0.02, 0.0};
  };
  // WHEN the updates come
  int standing_before = 0;
  int standing_after_set_off = 0;
  for (std::int64_t t_ns = kPeriod_ns; t_ns <= 310'000'000'000; t_ns += kPeriod_ns) {
    const double t_s = secondsFromNanoseconds(t_ns);
    fusion.update(alongRailUpdate(map, motion(t_s), t_ns));
    if (t_s > 1.0 && t_s <= kSetOff_s) standing_before += fusion.latest().standing_still ? 1 : 0;
    // A tenth of a second into the ramp its mean acceleration shows in the window.
    if (t_s > kSetOff_s + 0.1) standing_after_set_off += fusion.latest().standing_still ? 1 : 0;
  }
  // THEN it stands while it stands, and never once it has set off
  EXPECT_EQ(standing_before, 900);
  EXPECT_EQ(standing_after_set_off, 0);
}

TEST(TrackFusion, ACorrectionInTheMiddleOfATagsPassLeavesThePassWhereItWas) {
  // GIVEN the fusion started 0.5 m ahead of the crane (sigma 0.75 m), which passes at 0.5 m/s
  // two tags 1 m apart: the first one's fix, when its burst closes, corrects the solution in
  // the middle of the second one's burst. A strapdown fed exact increments takes each
  // correction, as the SINS does.
  constexpr char kFirst[] = "E2800000000000000000000A";
  constexpr char kSecond[] = "E2800000000000000000000B";
  const TrackMap map = straightTrack(200.0, {{kFirst, 150.0, 0.01}, {kSecond, 151.0, 0.01}});
  TrackNavigatorConfig config;
  config.hang_m = kHang_m;
  TrackFusion fusion(map, config);
  constexpr double kStart_m = 140.0;
  constexpr double kSpeed_mps = 0.5;
  fusion.start(alignedAt(map, kStart_m + 0.5), kStart_m + 0.5, 0.75);
  double offset_m = 0.5;  // the solution less the truth, along the rail
  double speed_offset_mps = 0.0;
  constexpr std::int64_t kRound_ns = 25'000'000;  // the reader's 40 Hz
  // WHEN it drives from 140 m to 155 m
  for (std::int64_t t_ns = kPeriod_ns; t_ns <= 30'000'000'000; t_ns += kPeriod_ns) {
    const double truth_m = kStart_m + kSpeed_mps * secondsFromNanoseconds(t_ns);
    if (t_ns % kRound_ns == 0) {
      for (const auto& [epc, tag_m] : {std::pair{kFirst, 150.0}, std::pair{kSecond, 151.0}}) {
        const double off_m = std::abs(truth_m - tag_m);
        if (off_m < 0.6) fusion.addRead({t_ns, 1, epc, 1, -50.0 - 20.0 * off_m});
      }
    }
    offset_m += speed_offset_mps * secondsFromNanoseconds(kPeriod_ns);
    const Motion motion{truth_m + offset_m, kSpeed_mps + speed_offset_mps, 0.0};
    const NavigationCorrection corrected = fusion.update(alongRailUpdate(map, motion, t_ns));
    const double corrected_m = map.project(corrected.state.position, motion.chainage_m).chainage_m;
    offset_m = corrected_m - truth_m;
    speed_offset_mps = corrected.state.v_n.dot(map.tangent(corrected_m)) - kSpeed_mps;
  }
  // THEN both passes are taken, and the solution lies on the crane to within the fixes' noise
  const std::vector<FixRecord> fixes = fusion.takeFixRecords();
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_TRUE(fixes[0].record.accepted);
  EXPECT_TRUE(fixes[1].record.accepted) << "NIS " << fixes[1].record.normalised_innovation_squared;
  EXPECT_LT(std::abs(offset_m), 0.03);
}

}  // namespace
}  // namespace monorail::navigation
