#include "monorail/simulation/crane_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "monorail/simulation/track_irregularity.hpp"

namespace monorail::simulation {
namespace {

using C = CraneState;
constexpr double kStep_s = 1e-3;
constexpr double kGravity_mps2 = 9.80665;

CraneParameters undamped() {
  CraneParameters p;
  p.wheel_damping_nspm = 0.0;
  p.guide_damping_nspm = 0.0;
  p.mount_damping_nspm = 0.0;
  p.mount_lateral_damping_nspm = 0.0;
  p.mount_roll_damping_nmsprad = 0.0;
  return p;
}

/// Period of a free oscillation of one coordinate, from its rising zero crossings.
double measuredPeriod_s(const CraneDynamics& dynamics, CraneState state, int coordinate,
                        double duration_s) {
  const TrackInput still;
  double first = -1.0;
  double last = -1.0;
  int crossings = 0;
  double previous = state.position(coordinate);
  const auto steps = static_cast<int>(duration_s / kStep_s);
  for (int k = 1; k <= steps; ++k) {
    state = dynamics.step(state, still, still, still, kStep_s);
    const double now = state.position(coordinate);
    if (previous < 0.0 && now >= 0.0) {
      const double t = (k - 1 + previous / (previous - now)) * kStep_s;  // linear interpolation
      if (first < 0.0) first = t;
      last = t;
      ++crossings;
    }
    previous = now;
  }
  return (last - first) / (crossings - 1);
}

TEST(CraneDynamics, CabHeaveAndPitchHaveTheirClosedFormFrequencies) {
  // GIVEN symmetric mounts (heave and pitch decouple) and a driving unit held by stiff wheels
  CraneParameters p = undamped();
  p.fore_mount_arm_m = p.aft_mount_arm_m = 0.75;
  p.wheel_stiffness_npm = 1e9;
  p.driving_unit_mass_kg = 1e6;  // held still: its own mode is far above and never excited
  const CraneDynamics dynamics(p);
  // THEN heave: omega^2 = 4 k5 / m1; pitch: omega^2 = 2 k5 (a1^2 + a2^2) / Jy
  const double heave_period =
      2.0 * std::numbers::pi / std::sqrt(4.0 * p.mount_stiffness_npm / p.cab_mass_kg);
  const double pitch_period =
      2.0 * std::numbers::pi /
      std::sqrt(2.0 * p.mount_stiffness_npm * 2.0 * 0.75 * 0.75 / p.cab_pitch_inertia_kgm2);
  CraneState heave;
  heave.x(C::kCabHeave) = 0.01;
  CraneState pitch;
  pitch.x(C::kCabPitch) = 0.01;
  // 0.1 %: RK4 at 1 kHz on a 3 Hz mode shifts the period by (omega dt)^4 / 120 ~ 1e-7; the
  // zero-crossing interpolation adds about 1e-5.
  EXPECT_NEAR(measuredPeriod_s(dynamics, heave, C::kCabHeave, 10.0) / heave_period, 1.0, 1e-3);
  EXPECT_NEAR(measuredPeriod_s(dynamics, pitch, C::kCabPitch, 10.0) / pitch_period, 1.0, 1e-3);
}

TEST(CraneDynamics, HangingCabRollsLikeAPendulumAboutItsMounts) {
  // GIVEN rigid hanger links and a driving unit held by stiff guide wheels
  CraneParameters p = undamped();
  p.mount_lateral_stiffness_npm = 2e7;
  p.guide_stiffness_npm = 1e9;
  p.driving_unit_mass_kg = 1e6;
  const CraneDynamics dynamics(p);
  // THEN omega^2 = m g h / (Jx + m h^2), a compound pendulum pivoting at the mounts
  const double h = p.mount_height_m;
  const double pendulum_period = 2.0 * std::numbers::pi *
                                 std::sqrt((p.cab_roll_inertia_kgm2 + p.cab_mass_kg * h * h) /
                                           (p.cab_mass_kg * kGravity_mps2 * h));
  CraneState roll;
  roll.x(C::kCabRoll) = 0.01;
  roll.x(C::kCabSway) = h * 0.01;  // the mount point starts where the unit is
  // 0.5 %: the links are finite (4 x 2e7 N/m against the pendulum's m g / h = 1.1e4 N/m), which
  // lengthens the period by under 0.1 %; the rest is the zero-crossing interpolation.
  EXPECT_NEAR(measuredPeriod_s(dynamics, roll, C::kCabRoll, 20.0) / pendulum_period, 1.0, 5e-3);
}

TEST(CraneDynamics, StaysAtRestOnAFlatTrackAndDampsAVerticalVibration) {
  const CraneDynamics dynamics{CraneParameters{}};
  const TrackInput flat;
  CraneState rest;
  for (int k = 0; k < 1000; ++k) rest = dynamics.step(rest, flat, flat, flat, kStep_s);
  EXPECT_EQ(rest.x, CraneState::Vector::Zero());

  CraneState moving;
  moving.x(C::kCabHeave) = 0.05;
  moving.x(C::kCabPitch) = 0.02;
  moving.x(C::kCabRoll) = 0.02;
  for (int k = 0; k < 20'000; ++k) moving = dynamics.step(moving, flat, flat, flat, kStep_s);
  // The vertical modes are damped by the mounts and wheels: after 20 s (60 periods of the
  // slowest) less than 1e-3 of the start is left. The roll is damped too, more slowly: the
  // hanger pins give its pendulum mode (0.40 Hz) 5 % of critical, e^(-0.05 * 2.54 * 20) = 8 %
  // after 20 s; the start also excites the sway mode, so only halving is asserted.
  EXPECT_LT(std::abs(moving.position(C::kCabHeave)), 5e-5);
  EXPECT_LT(std::abs(moving.position(C::kCabPitch)), 2e-5);
  EXPECT_LT(std::abs(moving.position(C::kUnitHeave)), 5e-5);
  EXPECT_LT(std::abs(moving.position(C::kCabRoll)), 0.5 * 0.02);
}

TEST(CraneDynamics, RungeKuttaConvergesAtFourthOrder) {
  // Halving the step divides the error at a fixed time by 16 for a fourth-order method.
  const CraneDynamics dynamics{CraneParameters{}};
  const auto run = [&](double dt_s) {
    CraneState state;
    state.x(C::kCabHeave) = 0.02;
    state.x(C::kCabPitch) = 0.01;
    state.x(C::kCabRoll) = 0.01;
    const TrackInput flat;
    const auto steps = static_cast<int>(std::lround(1.0 / dt_s));
    for (int k = 0; k < steps; ++k) state = dynamics.step(state, flat, flat, flat, dt_s);
    return state.x;
  };
  // Steps small against the stiffest mode (the wheels, 103 rad/s: omega dt = 0.05 and 0.025)
  // so that the ratio is in its asymptotic regime.
  const CraneState::Vector reference = run(3.125e-5);
  const double coarse = (run(5e-4) - reference).norm();
  const double fine = (run(2.5e-4) - reference).norm();
  EXPECT_NEAR(coarse / fine, 16.0, 1.5);
}

struct Range {
  double low;
  double high;
};

TEST(CraneVibration, StaysInThePapersRangesAt2MpsOnLevel6) {
  // GIVEN the default crane on the default track at 2 m/s for 150 s (after 5 s to settle)
  const CraneParameters p;
  const CraneDynamics dynamics(p);
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const TrackIrregularity vertical(defaultVerticalTrack(), 400.0, seed);
    const TrackIrregularity lateral(defaultLateralTrack(), 400.0, seed + 1000);
    const auto input = [&](double t) {
      return trackInput(p, vertical, lateral, 10.0 + 2.0 * t, 2.0);
    };
    CraneState state;
    state.x(C::kCabHeave) = state.x(C::kUnitHeave) = input(0.0).z3_m;
    Range heave{1e9, -1e9};
    Range pitch{1e9, -1e9};
    for (int k = 0; k < 155'000; ++k) {
      const double t = k * kStep_s;
      state = dynamics.step(state, input(t), input(t + 0.5 * kStep_s), input(t + kStep_s), kStep_s);
      if (t < 5.0) continue;
      heave = {std::min(heave.low, state.position(C::kCabHeave)),
               std::max(heave.high, state.position(C::kCabHeave))};
      pitch = {std::min(pitch.low, state.position(C::kCabPitch)),
               std::max(pitch.high, state.position(C::kCabPitch))};
    }
    // THEN heave and pitch reach the paper's extremes (Figures 12 and 13: -0.18..0.19 m and
    // -1.1..1.6 deg) within a factor of 1.5 either way
    constexpr double kDeg = std::numbers::pi / 180.0;
    EXPECT_LT(heave.low, -0.18 / 1.5) << seed;
    EXPECT_GT(heave.low, -0.18 * 1.5) << seed;
    EXPECT_GT(heave.high, 0.19 / 1.5) << seed;
    EXPECT_LT(heave.high, 0.19 * 1.5) << seed;
    EXPECT_LT(pitch.low, -1.1 / 1.5 * kDeg) << seed;
    EXPECT_GT(pitch.low, -1.1 * 1.5 * kDeg) << seed;
    EXPECT_GT(pitch.high, 1.6 / 1.5 * kDeg) << seed;
    EXPECT_LT(pitch.high, 1.6 * 1.5 * kDeg) << seed;
  }
}

TEST(CraneParameters, ValidationNamesTheField) {
  CraneParameters p;
  p.cab_mass_kg = -5.0;
  auto result = validate(p);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message.rfind("cab_mass_kg: expected a positive value", 0), 0u);
  p = CraneParameters{};
  p.mount_damping_nspm = std::nan("");
  result = validate(p);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message.rfind("mount_damping_nspm:", 0), 0u);
  EXPECT_TRUE(validate(CraneParameters{}));
}

}  // namespace
}  // namespace monorail::simulation
