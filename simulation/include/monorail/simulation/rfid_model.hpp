#pragma once
// RFID tags on the rail and a UHF reader on the crane that reads them as real ones do: in
// bursts while the antenna passes a tag, one read per inventory round at most, with missed
// reads, tags missed for a whole pass, RSSI that falls with distance, and coarse timestamps.
#include <cstdint>
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"
#include "monorail/navigation/rfid_read.hpp"
#include "monorail/simulation/imu_error_model.hpp"

namespace monorail::simulation {

struct TagLayoutConfig {
  double first_tag_m = 50.0;     ///< chainage of the first tag
  double spacing_m = 100.0;      ///< between tags
  double survey_sigma_m = 0.01;  ///< 1 sigma of the surveyed chainage against the true one
  /// A tag the survey put wrong (1 for the first; 0: none), by misplaced_by_m more.
  int misplaced_tag = 0;
  double misplaced_by_m = 0.0;
};

struct Tag {
  std::string epc;                   ///< 96-bit EPC as 24 hexadecimal digits
  double true_chainage_m = 0.0;      ///< where it really is
  double surveyed_chainage_m = 0.0;  ///< what the survey says (tags.csv)
};

navigation::Result<navigation::Success> validate(const TagLayoutConfig& config);
std::vector<Tag> layTags(const TagLayoutConfig& config, double track_length_m, std::uint64_t seed);

struct ReaderConfig {
  int reader_id = 1;
  int antenna = 1;
  double antenna_offset_m = 0.0;  ///< antenna ahead of the IMU along the rail
  double read_zone_m = 1.2;       ///< length of rail over which a tag can answer
  double antenna_height_m = 0.3;  ///< antenna to tag at closest approach
  double read_rate_hz = 40.0;     ///< inventory rounds per second (Gen2, one tag in view)
  /// A round lasts its period times 1 +- this, uniformly: Gen2 rounds vary with their slots and
  /// replies. Rounds of a fixed period phase-lock to tags a whole number of rounds apart at a
  /// steady cruise, and every pass's edges then fall alike (measured: fixes 2 cm early on
  /// average at 2 m/s, docs/decisions/0020-the-drive-odometer.md).
  double round_jitter = 0.2;
  double read_miss_probability = 0.1;                ///< a round in the zone without a read
  double tag_miss_probability = 0.02;                ///< a whole pass without a read
  double rssi_at_1m_dbm = -55.0;                     ///< link budget of the reader, antenna and tag
  double path_loss_exponent = 2.0;                   ///< free space
  double rssi_noise_dbm = 2.0;                       ///< 1 sigma, multipath and tag orientation
  std::int64_t timestamp_resolution_ns = 1'000'000;  ///< reader clock: 1 ms
};

navigation::Result<navigation::Success> validate(const ReaderConfig& config);

/// Runs the inventory rounds as time advances. Call with increasing round times.
class RfidReaderModel {
 public:
  RfidReaderModel(const ReaderConfig& config, const std::vector<Tag>& tags, std::uint64_t seed);
  double roundPeriod_s() const { return 1.0 / config_.read_rate_hz; }
  /// The time of the next round, from 0 on: each call one round later.
  std::int64_t nextRound_ns();
  /// One inventory round at t with the IMU at chainage s; appends the reads it makes.
  void round(std::int64_t t_ns, double imu_chainage_m, std::vector<navigation::RfidRead>& reads);

 private:
  ReaderConfig config_;
  const std::vector<Tag>& tags_;
  std::vector<bool> in_zone_;
  std::vector<bool> dead_this_pass_;
  GaussianSource gaussian_;
  std::mt19937_64 uniform_engine_;
  std::mt19937_64 round_engine_;
  std::int64_t next_round_ns_ = 0;
  double uniform();
};

}  // namespace monorail::simulation
