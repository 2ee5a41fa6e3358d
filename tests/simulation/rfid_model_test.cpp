#include "monorail/simulation/rfid_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace monorail::simulation {
namespace {

struct PassStatistics {
  int rounds_in_zone = 0;
  int reads = 0;
  int passes = 0;
  int silent_passes = 0;
  double max_distance_m = 0.0;
  double min_span_m = 1e9;  ///< of the passes with reads: last read minus first read
  double rssi_near_sum = 0.0;
  int rssi_near_count = 0;
  double rssi_far_sum = 0.0;
  int rssi_far_count = 0;
};

/// The crane at 2 m/s past 400 tags every 10 m, the reader's rounds every 25 ms.
PassStatistics drivePastTags(const ReaderConfig& config) {
  TagLayoutConfig layout;
  layout.first_tag_m = 10.0;
  layout.spacing_m = 10.0;
  layout.survey_sigma_m = 0.0;
  const std::vector<Tag> tags = layTags(layout, 4000.0, 1);
  RfidReaderModel reader(config, tags, 99);
  PassStatistics stats;
  std::map<std::string, std::pair<double, double>> span;  // first and last read chainage
  std::vector<navigation::RfidRead> reads;
  const auto round_ns = static_cast<std::int64_t>(std::llround(1e9 / config.read_rate_hz));
  for (std::int64_t t_ns = 0; t_ns < 2005'000'000'000; t_ns += round_ns) {
    const double s = 2.0 * static_cast<double>(t_ns) * 1e-9;
    reads.clear();
    reader.round(t_ns, s, reads);
    for (const Tag& tag : tags) {
      if (std::abs(s - tag.true_chainage_m) <= 0.5 * config.read_zone_m) ++stats.rounds_in_zone;
    }
    for (const navigation::RfidRead& read : reads) {
      ++stats.reads;
      const double tag_s = 10.0 * std::stoi(read.epc.substr(14));
      const double distance = std::abs(s - tag_s);
      stats.max_distance_m = std::max(stats.max_distance_m, distance);
      auto [it, fresh] = span.try_emplace(read.epc, s, s);
      it->second.second = s;
      if (distance < 0.1) {
        stats.rssi_near_sum += read.rssi_dbm;
        ++stats.rssi_near_count;
      } else if (distance > 0.5) {
        stats.rssi_far_sum += read.rssi_dbm;
        ++stats.rssi_far_count;
      }
      EXPECT_EQ(read.t_ns % config.timestamp_resolution_ns, 0);
    }
  }
  stats.passes = static_cast<int>(tags.size());
  stats.silent_passes = stats.passes - static_cast<int>(span.size());
  for (const auto& [epc, first_last] : span) {
    stats.min_span_m = std::min(stats.min_span_m, first_last.second - first_last.first);
  }
  return stats;
}

TEST(RfidReaderModel, BurstsMatchTheZoneTheMissRatesAndThePathLoss) {
  ReaderConfig config;
  config.tag_miss_probability = 0.05;
  const PassStatistics stats = drivePastTags(config);
  // Reads never come from beyond the zone, and a pass spans nearly all of it (rounds every
  // 5 cm at 2 m/s; a missed read at either end shortens it by a round or two).
  EXPECT_LE(stats.max_distance_m, 0.5 * config.read_zone_m);
  EXPECT_GT(stats.max_distance_m, 0.5 * config.read_zone_m - 0.05);
  // Live passes: reads over rounds is 1 - p_read_miss; binomial sigma over ~9000 rounds is
  // 0.3 %, the silent passes' rounds add their own spread: 2 % is ample and still tight.
  const double live_fraction = 1.0 - static_cast<double>(stats.silent_passes) / stats.passes;
  const double read_fraction = stats.reads / (stats.rounds_in_zone * live_fraction);
  EXPECT_NEAR(read_fraction, 1.0 - config.read_miss_probability, 0.02);
  // Silent passes: 400 passes at 5 %, sigma 1.1 %; four sigma.
  EXPECT_NEAR(1.0 - live_fraction, config.tag_miss_probability, 0.044);
  EXPECT_GT(stats.min_span_m, 0.5 * config.read_zone_m);
  // RSSI: -20 log10 of the distance; near the tag (0.3 m) against past 0.5 m along (0.58 m and
  // more): at least 5 dB apart on average (the mean distances give about 7 dB).
  EXPECT_GT(stats.rssi_near_sum / stats.rssi_near_count - stats.rssi_far_sum / stats.rssi_far_count,
            5.0);
}

TEST(TagLayout, SpacesTagsAndScattersTheSurvey) {
  TagLayoutConfig layout;
  layout.survey_sigma_m = 0.02;
  const std::vector<Tag> tags = layTags(layout, 1000.0, 3);
  ASSERT_EQ(tags.size(), 10u);  // 50, 150, ..., 950
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    EXPECT_DOUBLE_EQ(tags[i].true_chainage_m, 50.0 + 100.0 * i);
    EXPECT_EQ(tags[i].epc.size(), 24u);
    const double error = tags[i].surveyed_chainage_m - tags[i].true_chainage_m;
    sum_squares += error * error;
  }
  // Ten draws: the RMS lies within a factor of two of sigma (chi-square, 10 dof, 99.9 %).
  const double rms = std::sqrt(sum_squares / tags.size());
  EXPECT_GT(rms, 0.01);
  EXPECT_LT(rms, 0.04);
}

TEST(ReaderConfig, ValidationNamesTheField) {
  ReaderConfig config;
  config.read_miss_probability = 1.5;
  const auto result = validate(config);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message.rfind("read_miss_probability: expected a value in [0", 0), 0u);
}

}  // namespace
}  // namespace monorail::simulation
