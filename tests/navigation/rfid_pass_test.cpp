#include "monorail/navigation/rfid_pass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <vector>

#include "monorail/simulation/rfid_model.hpp"
#include "monorail/simulation/track_geometry.hpp"
#include "straight_track.hpp"

namespace monorail::navigation {
namespace {

constexpr double kSpeed_mps = 2.0;
/// Reads fall every 5 cm; tags off that lattice, so that each pass meets them at another phase.
constexpr double kTagSpacing_m = 50.0173;

struct PassRun {
  std::vector<RfidFix> fixes;
  std::vector<RfidEvent> events;
  std::set<std::string> tags_read;
  int tags_passed = 0;
};

/// A straight 2100 m rail with exactly surveyed tags from 50 m on, `spacing_m` apart.
struct TaggedRail {
  std::vector<simulation::Tag> tags;
  TrackMap map;
};
TaggedRail taggedRail(double spacing_m) {
  simulation::TrackGeometryConfig geometry_config;
  geometry_config.segments = {{2100.0, 0.0, 0.0, 0.0, 0.0}};
  const simulation::TrackGeometry geometry(geometry_config);
  std::vector<TrackVertex> vertices;
  for (double s = 0.0; s <= 2100.0; s += 1.0)
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
  simulation::TagLayoutConfig layout;
  layout.first_tag_m = 50.0;
  layout.spacing_m = spacing_m;
  layout.survey_sigma_m = 0.0;  // the survey is exact here: the fix's own error is measured
  std::vector<simulation::Tag> tags = simulation::layTags(layout, 2050.0, 1);
  std::vector<SurveyedTag> surveyed;
  for (const simulation::Tag& tag : tags)
    surveyed.push_back({tag.epc, tag.surveyed_chainage_m, 1e-6});
  TrackMap map = std::move(TrackMap::build(vertices, surveyed)).value();
  return {std::move(tags), std::move(map)};
}

/// The crane at 2 m/s past tags every 50 m, the navigation perfect, the simulator's reader.
PassRun drive(const simulation::ReaderConfig& reader_config, int extra_unknown_reads = 0) {
  const auto [tags, map] = taggedRail(kTagSpacing_m);
  simulation::RfidReaderModel reader(reader_config, tags, 5);
  RfidPassDetector detector(map, RfidPassConfig{});
  PassRun run;
  run.tags_passed = static_cast<int>(tags.size());
  std::vector<RfidRead> reads;
  const auto round_ns = static_cast<std::int64_t>(std::llround(1e9 / reader_config.read_rate_hz));
  for (std::int64_t t_ns = 0; t_ns < 1040'000'000'000; t_ns += round_ns) {
    const double s = 10.0 + kSpeed_mps * static_cast<double>(t_ns) * 1e-9;
    reads.clear();
    reader.round(t_ns, s, reads);
    for (const RfidRead& read : reads) {
      run.tags_read.insert(read.epc);
      // The navigation's chainage at the read's (coarse) timestamp.
      detector.addRead(read, 10.0 + kSpeed_mps * static_cast<double>(read.t_ns) * 1e-9);
    }
    if (extra_unknown_reads > 0 && t_ns == 100 * round_ns) {
      for (int i = 0; i < extra_unknown_reads; ++i) {
        detector.addRead({t_ns + i * round_ns, 1, "FFFF0000FFFF0000FFFF0000", 1, -50.0}, s);
      }
    }
    detector.advance(t_ns, s);
  }
  run.fixes = detector.takeFixes();
  run.events = detector.takeEvents();
  return run;
}

TEST(RfidPassDetector, FixesLandOnTheTagWithAnHonestSigma) {
  // GIVEN the default reader (1.2 m zone, 40 Hz, 10 % missed reads, 2 dB RSSI noise)
  const PassRun run = drive(simulation::ReaderConfig{});
  ASSERT_GT(run.fixes.size(), 30u);
  double sum = 0.0;
  double squares = 0.0;
  double nees = 0.0;
  int peaks = 0;
  for (const RfidFix& fix : run.fixes) {
    const double error = fix.navigation_chainage_m - fix.imu_chainage_m;
    sum += error;
    squares += error * error;
    nees += (error / fix.sigma_m) * (error / fix.sigma_m);
    if (fix.from_rssi_peak) ++peaks;
  }
  const double n = static_cast<double>(run.fixes.size());
  RecordProperty("fix_mean_m", std::to_string(sum / n));
  RecordProperty("fix_rms_m", std::to_string(std::sqrt(squares / n)));
  RecordProperty("fix_nees", std::to_string(nees / n));
  std::printf("fixes: mean %.4f m, rms %.4f m, nees %.3f\n", sum / n, std::sqrt(squares / n),
              nees / n);
  // THEN the fixes are unbiased and two centimetres good: the mean within 1 cm (the reads'
  // 1 ms stamps lag the true time by 0.5 ms, 1 mm at 2 m/s; the rest is the read timing and
  // RSSI noise over ~40 fixes; measured -4 mm), the rms below 3 cm (measured 1.8 cm, where the
  // RSSI peak alone gave 4.4 cm), and the normalised squared errors average between 0.5 and 2
  // (their chi-square spread over 40 fixes is about 0.22 around 1; measured 1.21)
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_LT(std::sqrt(squares / n), 0.03);
  EXPECT_GT(nees / n, 0.5);
  EXPECT_LT(nees / n, 2.0);
  EXPECT_GT(peaks, static_cast<int>(0.8 * n));
  for (const RfidFix& fix : run.fixes) {
    EXPECT_LT(std::abs(fix.navigation_chainage_m - fix.imu_chainage_m), 0.25) << fix.epc;
  }
}

TEST(RfidPassDetector, TheEdgesAloneAreAsSureAsTheirBurstsShortfallSays) {
  // GIVEN the simulator's reader with rounds 1 +- 20 % of their period long, a 0.8 m zone (16
  // reads at 2 m/s) and 10 % missed reads, past 410 tags 5 m apart, and fixes from the edges
  // alone (no RSSI peak)
  simulation::ReaderConfig reader_config;
  reader_config.read_zone_m = 0.8;
  const auto [tags, map] = taggedRail(5.0173);
  simulation::RfidReaderModel reader(reader_config, tags, 7);
  RfidPassConfig pass_config;
  pass_config.read_zone_m = 0.8;
  pass_config.min_reads_for_peak = 1000;
  RfidPassDetector detector(map, pass_config);
  std::vector<RfidRead> reads;
  for (std::int64_t t_ns = reader.nextRound_ns(); t_ns < 1040'000'000'000;
       t_ns = reader.nextRound_ns()) {
    const double s = 10.0 + kSpeed_mps * static_cast<double>(t_ns) * 1e-9;
    reads.clear();
    reader.round(t_ns, s, reads);
    for (const RfidRead& read : reads)
      detector.addRead(read, 10.0 + kSpeed_mps * static_cast<double>(read.t_ns) * 1e-9);
    detector.advance(t_ns, s);
  }
  const std::vector<RfidFix> fixes = detector.takeFixes();
  ASSERT_GT(fixes.size(), 350u);
  double nees = 0.0;
  int inside = 0;
  for (const RfidFix& fix : fixes) {
    const double normalised = (fix.navigation_chainage_m - fix.imu_chainage_m) / fix.sigma_m;
    nees += normalised * normalised;
    if (std::abs(normalised) < 1.96) ++inside;
  }
  const double n = static_cast<double>(fixes.size());
  std::printf("edges alone: %zu fixes, nees %.3f, 95 %% interval holds %.3f\n", fixes.size(),
              nees / n, inside / n);
  // THEN their normalised squared errors average near 1 and their 95 % intervals hold the tag
  // at 93 to 99.5 % of the fixes (the spread of a mean over 400 uniform-like errors is under
  // 0.1; measured 0.89 and 0.977; the variance of decision 0014, from the shortfall less a
  // spacing, gave 0.53 and every fix inside)
  EXPECT_GT(nees / n, 0.8);
  EXPECT_LT(nees / n, 1.2);
  EXPECT_GT(inside / n, 0.93);
  EXPECT_LT(inside / n, 0.995);
}

TEST(RfidPassDetector, ReportsEveryTagPassedUnreadAndEveryUnknownBurst) {
  // GIVEN a reader that stays silent for a fifth of the passes, and 5 reads of a foreign tag
  simulation::ReaderConfig config;
  config.tag_miss_probability = 0.2;
  const PassRun run = drive(config, 5);
  int missed = 0;
  int unknown = 0;
  for (const RfidEvent& event : run.events) {
    if (event.kind == RfidEvent::Kind::kMissedTag) ++missed;
    if (event.kind == RfidEvent::Kind::kUnknownTag) ++unknown;
  }
  // THEN each silent pass is one missed-tag event, and the foreign burst one unknown-tag event
  EXPECT_EQ(missed, run.tags_passed - static_cast<int>(run.tags_read.size()));
  EXPECT_GT(missed, 0);
  EXPECT_EQ(unknown, 1);
  EXPECT_EQ(run.fixes.size(), run.tags_read.size());
}

/// The fix of one burst of reads every 5 cm, the antenna from `first_m` to `last_m` against a
/// tag at 100 m, with the navigation perfect. RSSI rises steadily, so no peak is fitted and
/// the fix is the edges' alone.
RfidFix edgesFixOfBurst(double first_m, double last_m) {
  constexpr char kEpc[] = "E2800000000000000000000A";
  const TrackMap map = straightTrack(200.0, {{kEpc, 100.0, 1e-6}});
  RfidPassDetector detector(map, RfidPassConfig{});
  constexpr double kStep_m = 0.05;
  constexpr std::int64_t kRound_ns = 25'000'000;  // 2 m/s
  const auto reads = static_cast<int>(std::lround((last_m - first_m) / kStep_m)) + 1;
  for (int i = 0; i < reads; ++i) {
    const double chainage = first_m + kStep_m * i;
    detector.addRead({kRound_ns * i, 1, kEpc, 1, -70.0 + 10.0 * (chainage - first_m)}, chainage);
  }
  detector.advance(kRound_ns * reads + 1'000'000'000, last_m + 2.0);
  const std::vector<RfidFix> fixes = detector.takeFixes();
  EXPECT_EQ(fixes.size(), 1u);
  return fixes.empty() ? RfidFix{} : fixes.front();
}

TEST(RfidPassDetector, ABurstShortOfTheZoneHasTheSigmaOfTheRoundsItMissed) {
  // GIVEN a burst over the whole 1.2 m zone (its first and last reads half a step inside), and
  // one that missed its first 30 cm
  const RfidFix full = edgesFixOfBurst(99.425, 100.575);
  const RfidFix shortened = edgesFixOfBurst(99.725, 100.575);
  // THEN the whole one lands on the tag with the phase's sigma alone, a step over sqrt(12)
  EXPECT_FALSE(full.from_rssi_peak);
  EXPECT_NEAR(full.navigation_chainage_m, 100.0, 1e-9);
  EXPECT_NEAR(full.sigma_m, 0.05 / std::sqrt(12.0), 1e-6);
  // ... and the short one is off by half of what it missed; its sigma counts the 6 rounds
  // missed, (6 + 1) steps over sqrt(12), so the error is within the sqrt(3) sigma that bounds
  // a middle of equally likely splits (the sigma of the mean number of misses was 1.9 cm)
  const double error = shortened.navigation_chainage_m - 100.0;
  EXPECT_NEAR(error, 0.15, 1e-9);
  EXPECT_NEAR(shortened.sigma_m, 0.35 / std::sqrt(12.0), 1e-6);
  EXPECT_LE(error, std::sqrt(3.0) * shortened.sigma_m);
}

TEST(RfidPassDetector, ATagReadWhileTheNavigationLagsIsNotReportedMissed) {
  // GIVEN a tag at 100 m read over its zone while the navigation, 1.5 m behind, still puts the
  // antenna more than half a zone short of it, every update after each read
  constexpr char kEpc[] = "E2800000000000000000000B";
  const TrackMap map = straightTrack(200.0, {{kEpc, 100.0, 1e-6}});
  RfidPassDetector detector(map, RfidPassConfig{});
  constexpr double kLag_m = 1.5;
  constexpr std::int64_t kRound_ns = 25'000'000;  // 2 m/s, a read every 5 cm
  std::int64_t t_ns = 0;
  for (double truth = 99.45; truth <= 100.55; truth += 0.05, t_ns += kRound_ns) {
    detector.addRead({t_ns, 1, kEpc, 1, -60.0}, truth - kLag_m);
    detector.advance(t_ns, truth - kLag_m);
  }
  // WHEN the navigation goes on past the tag, its fix taken and not yet corrected
  for (double nav = 99.1; nav <= 103.0; nav += 0.05, t_ns += kRound_ns) detector.advance(t_ns, nav);
  // THEN the pass gave its fix, and no missed-tag event
  EXPECT_EQ(detector.takeFixes().size(), 1u);
  for (const RfidEvent& event : detector.takeEvents()) {
    EXPECT_NE(event.kind, RfidEvent::Kind::kMissedTag) << event.epc;
  }
}

}  // namespace
}  // namespace monorail::navigation
