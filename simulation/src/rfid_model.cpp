#include "monorail/simulation/rfid_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "monorail/navigation/validation.hpp"

namespace monorail::simulation {

namespace {

/// An EPC of the project's own header (E2 80 ..) with the tag's index in the last 8 digits.
std::string epcOf(std::size_t index) {
  char text[25];
  std::snprintf(text, sizeof(text), "E2801160600000%010zu", index);
  return text;
}

}  // namespace

navigation::Result<navigation::Success> validate(const TagLayoutConfig& c) {
  for (const auto& check :
       {navigation::requireInRange("first_tag_m", c.first_tag_m, 0.0, 1e6),
        navigation::requireInRange("spacing_m", c.spacing_m, 1.0, 1e5),
        navigation::requireInRange("survey_sigma_m", c.survey_sigma_m, 0.0, 10.0),
        navigation::requireInRange("misplaced_tag", c.misplaced_tag, 0.0, 1e6),
        navigation::requireInRange("misplaced_by_m", c.misplaced_by_m, -100.0, 100.0)}) {
    if (!check) return check;
  }
  return navigation::Success{};
}

std::vector<Tag> layTags(const TagLayoutConfig& config, double track_length_m, std::uint64_t seed) {
  GaussianSource gaussian(seed);
  std::vector<Tag> tags;
  // A tag sits on a beam, not at the rail's very end, where its survey could put it off the
  // track.
  constexpr double kEndClearance_m = 1.0;
  for (double s = config.first_tag_m; s <= track_length_m - kEndClearance_m;
       s += config.spacing_m) {
    Tag tag;
    tag.epc = epcOf(tags.size() + 1);
    tag.true_chainage_m = s;
    tag.surveyed_chainage_m = s + config.survey_sigma_m * gaussian.next();
    if (static_cast<int>(tags.size()) + 1 == config.misplaced_tag) {
      tag.surveyed_chainage_m += config.misplaced_by_m;
    }
    tags.push_back(tag);
  }
  return tags;
}

navigation::Result<navigation::Success> validate(const ReaderConfig& c) {
  for (const auto& check : {
           navigation::requireInRange("reader_id", c.reader_id, 0, 65535),
           navigation::requireInRange("antenna", c.antenna, 1, 64),
           navigation::requireInRange("antenna_offset_m", c.antenna_offset_m, -50.0, 50.0),
           navigation::requireInRange("read_zone_m", c.read_zone_m, 0.05, 20.0),
           navigation::requireInRange("antenna_height_m", c.antenna_height_m, 0.01, 10.0),
           navigation::requireInRange("read_rate_hz", c.read_rate_hz, 1.0, 1000.0),
           navigation::requireInRange("round_jitter", c.round_jitter, 0.0, 0.9),
           navigation::requireInRange("read_miss_probability", c.read_miss_probability, 0.0, 1.0),
           navigation::requireInRange("tag_miss_probability", c.tag_miss_probability, 0.0, 1.0),
           navigation::requireInRange("rssi_at_1m_dbm", c.rssi_at_1m_dbm, -120.0, 0.0),
           navigation::requireInRange("path_loss_exponent", c.path_loss_exponent, 1.0, 6.0),
           navigation::requireInRange("rssi_noise_dbm", c.rssi_noise_dbm, 0.0, 20.0),
           navigation::requireInRange("timestamp_resolution_ns",
                                      static_cast<double>(c.timestamp_resolution_ns), 1.0, 1e9),
       }) {
    if (!check) return check;
  }
  return navigation::Success{};
}

RfidReaderModel::RfidReaderModel(const ReaderConfig& config, const std::vector<Tag>& tags,
                                 std::uint64_t seed)
    : config_(config),
      tags_(tags),
      in_zone_(tags.size(), false),
      dead_this_pass_(tags.size(), false),
      gaussian_(seed),
      uniform_engine_(seed ^ 0x9E3779B97F4A7C15ULL),
      round_engine_(seed ^ 0xC2B2AE3D27D4EB4FULL) {}

std::int64_t RfidReaderModel::nextRound_ns() {
  const std::int64_t round_ns = next_round_ns_;
  const double u = static_cast<double>(round_engine_() >> 11) * 0x1.0p-53;
  const double period_ns = 1e9 * roundPeriod_s() * (1.0 + config_.round_jitter * (2.0 * u - 1.0));
  next_round_ns_ += std::max<std::int64_t>(1, std::llround(period_ns));
  return round_ns;
}

double RfidReaderModel::uniform() {
  return static_cast<double>(uniform_engine_() >> 11) * 0x1.0p-53;
}

void RfidReaderModel::round(std::int64_t t_ns, double imu_chainage_m,
                            std::vector<navigation::RfidRead>& reads) {
  const double antenna_m = imu_chainage_m + config_.antenna_offset_m;
  const double half_zone = 0.5 * config_.read_zone_m;
  for (std::size_t i = 0; i < tags_.size(); ++i) {
    const double along = antenna_m - tags_[i].true_chainage_m;
    const bool inside = std::abs(along) <= half_zone;
    if (inside && !in_zone_[i]) {
      // A new pass: the tag may stay silent all through it (detuned, shadowed by the beam).
      dead_this_pass_[i] = uniform() < config_.tag_miss_probability;
    }
    in_zone_[i] = inside;
    if (!inside || dead_this_pass_[i] || uniform() < config_.read_miss_probability) {
      continue;
    }
    const double distance = std::hypot(along, config_.antenna_height_m);
    navigation::RfidRead read;
    // The reader stamps the read with its own clock's resolution.
    read.t_ns = t_ns - t_ns % config_.timestamp_resolution_ns;
    read.reader_id = config_.reader_id;
    read.epc = tags_[i].epc;
    read.antenna = config_.antenna;
    read.rssi_dbm = config_.rssi_at_1m_dbm -
                    10.0 * config_.path_loss_exponent * std::log10(distance) +
                    config_.rssi_noise_dbm * gaussian_.next();
    reads.push_back(read);
  }
}

}  // namespace monorail::simulation
