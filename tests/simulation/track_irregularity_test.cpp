#include "monorail/simulation/track_irregularity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace monorail::simulation {
namespace {

TrackIrregularityConfig randomOnly() {
  TrackIrregularityConfig config;
  config.joint_depth_m = 0.0;
  config.suspension_sag_m = 0.0;
  return config;
}

TEST(RoughnessCoefficient, EqualsTable2) {
  const double table2[] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int level = 1; level <= 8; ++level) {
    EXPECT_DOUBLE_EQ(roughnessCoefficient_m3(level), table2[level - 1] * 1e-6) << level;
  }
}

TEST(TrackIrregularity, VarianceIsPiN0SquaredGqOverTwoN00) {
  // GIVEN 200 km of level-6 track on a 0.1 m grid
  TrackIrregularityConfig config = randomOnly();
  config.grid_step_m = 0.1;
  constexpr double kLength_m = 200'000.0;
  const TrackIrregularity track(config, kLength_m, 5);
  double sum = 0.0;
  double sum_squares = 0.0;
  int count = 0;
  for (double s = 0.0; s < kLength_m; s += config.grid_step_m) {
    const double z = track.randomHeight_m(s);
    sum += z;
    sum_squares += z * z;
    ++count;
  }
  const double mean = sum / count;
  const double variance = sum_squares / count - mean * mean;
  const double expected = std::numbers::pi * 0.1 * 0.1 * roughnessCoefficient_m3(6) / (2.0 * 0.011);
  // The estimator's relative spread is sqrt(2 tau / L) with tau = 1/(2 pi n00) = 14.5 m: 1.2 %.
  // 5 % is four of those.
  EXPECT_NEAR(variance / expected, 1.0, 0.05);
}

/// One-sided spatial PSD at `frequency_per_m`, averaged over Hann-windowed segments.
double estimatedSpectrum(const TrackIrregularity& track, double step_m, double length_m,
                         double segment_m, double frequency_per_m) {
  const auto per_segment = static_cast<int>(segment_m / step_m);
  std::vector<double> window(static_cast<std::size_t>(per_segment));
  double window_power = 0.0;
  for (int k = 0; k < per_segment; ++k) {
    window[static_cast<std::size_t>(k)] =
        0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / per_segment);
    window_power += window[static_cast<std::size_t>(k)] * window[static_cast<std::size_t>(k)];
  }
  double total = 0.0;
  int segments = 0;
  // Half-overlapping segments.
  for (double start = 0.0; start + segment_m <= length_m; start += 0.5 * segment_m) {
    std::complex<double> sum = 0.0;
    for (int k = 0; k < per_segment; ++k) {
      const double phase = -2.0 * std::numbers::pi * frequency_per_m * k * step_m;
      sum += window[static_cast<std::size_t>(k)] * track.randomHeight_m(start + k * step_m) *
             std::polar(1.0, phase);
    }
    total += 2.0 * step_m * std::norm(sum) / window_power;
    ++segments;
  }
  return total / segments;
}

TEST(TrackIrregularity, SpectrumHasTheLevelOfGqAtN0AndItsCornerAtN00) {
  // Gq(n) = Gq(n0) n0^2 / (n^2 + n00^2): Gq(n0) at n0 (within 1.2 %, as n00 << n0) and half
  // the plateau at n00.
  TrackIrregularityConfig config = randomOnly();
  config.grid_step_m = 0.1;
  constexpr double kLength_m = 400'000.0;
  const TrackIrregularity track(config, kLength_m, 9);
  const double gq = roughnessCoefficient_m3(6);
  const auto theory = [&](double n) { return gq * 0.01 / (n * n + 0.011 * 0.011); };
  // 799 half-overlapping Hann segments of 1 km: each estimate spreads by about 5 %; 20 % is
  // four of those.
  for (const double n : {0.1, 0.011, 0.03}) {
    EXPECT_NEAR(estimatedSpectrum(track, 0.1, kLength_m, 1000.0, n) / theory(n), 1.0, 0.2)
        << "n=" << n;
  }
}

TEST(TrackIrregularity, SameSeedSameTrackOtherSeedOtherTrack) {
  const TrackIrregularityConfig config;
  const TrackIrregularity a(config, 500.0, 42);
  const TrackIrregularity b(config, 500.0, 42);
  const TrackIrregularity c(config, 500.0, 43);
  int differing = 0;
  for (double s = 0.0; s < 500.0; s += 0.37) {
    ASSERT_EQ(a.height_m(s), b.height_m(s));
    if (a.height_m(s) != c.height_m(s)) ++differing;
  }
  EXPECT_GT(differing, 1000);
}

TEST(TrackIrregularity, BeamJointsDipAndTheBeamSagsBetweenChains) {
  TrackIrregularityConfig config;
  config.roughness_level = 1;
  const TrackIrregularity track(config, 100.0, 1);
  const auto structural = [&](double s) { return track.height_m(s) - track.randomHeight_m(s); };
  // At a joint (and a chain): the full V-gap depth, no sag.
  EXPECT_NEAR(structural(30.0), -config.joint_depth_m, 1e-12);
  // Mid-span: the full sag, no joint.
  EXPECT_NEAR(structural(31.5), -config.suspension_sag_m, 1e-12);
  // Half-way down the V.
  EXPECT_NEAR(
      structural(30.015),
      -0.5 * config.joint_depth_m -
          0.5 * config.suspension_sag_m * (1.0 - std::cos(2.0 * std::numbers::pi * 0.015 / 3.0)),
      1e-12);
}

TEST(TrackIrregularity, SlopeIsTheDerivativeOfTheHeight) {
  const TrackIrregularityConfig config;
  const TrackIrregularity track(config, 100.0, 3);
  // Inside one grid cell and away from the V-gap edges the profile is smooth or linear.
  for (const double s : {10.004, 47.3312, 61.5007}) {
    const double h = 1e-6;
    const double numeric = (track.height_m(s + h) - track.height_m(s - h)) / (2.0 * h);
    EXPECT_NEAR(track.slope(s), numeric, 1e-6) << s;
  }
}

TEST(TrackIrregularityConfig, ValidationNamesTheField) {
  TrackIrregularityConfig config;
  config.roughness_level = 9;
  auto result = validate(config);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message, "roughness_level: expected a level of Table 2, 1..8, got 9");
  config.roughness_level = 6;
  config.beam_length_m = std::nan("");
  result = validate(config);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message.rfind("beam_length_m: expected a value in", 0), 0u);
  EXPECT_TRUE(validate(TrackIrregularityConfig{}));
}

}  // namespace
}  // namespace monorail::simulation
