#pragma once
// From RFID reads to fixes: the reads of one tag while the antenna passes it form a burst; the
// burst's moment of passing is found from the navigation's chainage during it, by the middle of
// the first and last reads (the read zone is symmetric about the tag) weighed with the peak of
// a parabola fitted to RSSI against chainage (RSSI is highest abreast of the tag), or by the
// middle alone with too few reads or no clear peak. Tags that are not in the
// survey are reported and ignored; a surveyed tag passed without a read is a missed-tag event.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "monorail/navigation/result.hpp"
#include "monorail/navigation/rfid_read.hpp"
#include "monorail/navigation/track_map.hpp"

namespace monorail::navigation {

struct RfidPassConfig {
  double burst_gap_s = 0.5;       ///< a burst ends when its tag has been silent this long
  double antenna_offset_m = 0.0;  ///< antenna ahead of the IMU along the rail
  /// Where a tag can answer: a burst shorter than this missed rounds at its edges, and a tag
  /// half of it behind the antenna without a read was missed.
  double read_zone_m = 1.2;
  int min_reads_for_peak = 6;  ///< fewer reads: the edges method
};

Result<Success> validate(const RfidPassConfig& config);

/// One pass of a tag, as a measurement of where the IMU was.
struct RfidFix {
  std::string epc;
  std::int64_t t_ns = 0;               ///< when the antenna was abreast of the tag
  double imu_chainage_m = 0.0;         ///< surveyed tag chainage less the antenna offset: the truth
  double navigation_chainage_m = 0.0;  ///< what the navigation said at t_ns, in its reads' frame
  double sigma_m = 0.0;                ///< 1 sigma of the pass timing in chainage and of the survey
  int reads = 0;
  bool from_rssi_peak = false;  ///< the RSSI peak was weighed in, besides the edges
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, RfidFix& f) {
  a(f.epc, f.t_ns, f.imu_chainage_m, f.navigation_chainage_m, f.sigma_m, f.reads, f.from_rssi_peak);
}

struct RfidEvent {
  enum class Kind { kUnknownTag, kMissedTag };
  Kind kind;
  std::string epc;
  std::int64_t t_ns = 0;
  double chainage_m = 0.0;  ///< the navigation's, when the event was decided
};
/// Its state, for a checkpoint (state_archive.hpp).
template <typename Archive>
void archive(Archive& a, RfidEvent& e) {
  a(e.kind, e.epc, e.t_ns, e.chainage_m);
}

class RfidPassDetector {
 public:
  RfidPassDetector(const TrackMap& map, const RfidPassConfig& config);

  /// A read, with the navigation's chainage of the IMU at the read's time in a frame that its
  /// corrections do not move: a burst's reads straddle corrections, and read in the frames of
  /// their moments, a correction within the burst moves the pass (TrackFusion gives its
  /// chainage less the along-track corrections fed back until then).
  void addRead(const RfidRead& read, double navigation_chainage_m);
  /// Starts afresh with the antenna at `navigation_chainage_m`: open bursts are dropped (their
  /// chainages belong to a solution that is gone) and tags behind it count as passed.
  void restart(double navigation_chainage_m);
  /// Time moves on: closes bursts that have ended and judges tags left behind unread.
  void advance(std::int64_t t_ns, double navigation_chainage_m);

  std::vector<RfidFix> takeFixes();
  std::vector<RfidEvent> takeEvents();

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(open_, unknown_reported_, read_this_pass_, passed_, fixes_, events_);
    a.require(read_this_pass_.size() == map_.tags().size() && passed_.size() == map_.tags().size(),
              "the pass detector's tags, of another survey");
    for (const auto& [epc, burst] : open_) {
      a.require(map_.findTag(epc) != nullptr && !burst.samples.empty(),
                "a pass under way of no surveyed tag, or of no read");
    }
  }

 private:
  struct Sample {
    std::int64_t t_ns;
    double chainage_m;
    double rssi_dbm;
    template <typename Archive>
    void archive(Archive& a) {
      a(t_ns, chainage_m, rssi_dbm);
    }
  };
  struct Burst {
    std::vector<Sample> samples;
    template <typename Archive>
    void archive(Archive& a) {
      a(samples);
    }
  };
  struct Estimate {
    double chainage_m;
    double sigma_m;
  };
  /// Where RSSI peaks along the burst, or nothing without a clear peak inside it.
  static std::optional<Estimate> rssiPeak(const std::vector<Sample>& samples, double middle);
  /// The chainage between consecutive reads of a burst, 0 with a single read.
  static double readSpacing(const std::vector<Sample>& samples);
  /// The share of its rounds the reader missed inside the burst, drawn towards a prior.
  static double missProbability(const std::vector<Sample>& samples, double spacing);
  /// The variance of the middle of the first and last reads, for a burst `shortfall_m` shorter
  /// than the read zone with reads every `spacing_m` (at least the zone edge's sharpness),
  /// each round missed with `miss_probability`.
  static double edgesVariance(double shortfall_m, double spacing_m, double miss_probability);
  RfidFix fixOf(const SurveyedTag& tag, const Burst& burst) const;

  const TrackMap& map_;
  RfidPassConfig config_;
  /// Ordered, so that bursts closing together give their fixes in an order set by the inputs.
  std::map<std::string, Burst> open_;
  std::unordered_map<std::string, std::int64_t> unknown_reported_;
  std::vector<bool> read_this_pass_;  ///< per surveyed tag, since the antenna last passed it
  std::vector<bool> passed_;          ///< per surveyed tag, the antenna is beyond it
  std::vector<RfidFix> fixes_;
  std::vector<RfidEvent> events_;
};

}  // namespace monorail::navigation
