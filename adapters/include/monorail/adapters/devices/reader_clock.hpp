#pragma once
// A network reader's clock (UTC microseconds, kept by NTP or by hand) mapped to the host's
// CLOCK_MONOTONIC, the time base the serial IMU's samples are stamped in.
//
// The model: host time = reader time + an offset that changes slowly. Each message that
// carries a reader time, taken when it arrives, bounds the offset from above (it arrived after
// it was sent); the offset is the smallest of these over the last window_s: the reader's
// clock plus the least delay the network showed, a few hundred microseconds on a LAN.
// A bound more than jump_s below the offset is the reader's clock stepped forward: taken at
// once. A bound more than jump_s above it is a message delayed, or the clock set back: a step
// only when kConfirmations messages in a row say so, so that one late report does not move the
// reads' times; the reads of such a message are not mapped (a late message's would come out
// late, a stepped clock's early). A step back smaller than jump_s goes unseen until the old
// bounds leave the window: reads up to jump_s early for up to window_s.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

struct ReaderClockSettings {
  double window_s = 60.0;  ///< the offset is the least bound seen over this long, s
  double jump_s = 0.01;    ///< a bound this far from the offset may be the clock stepped, s
  double max_age_s = 5.0;  ///< a read older than this on arrival is not mapped, s
};

class ReaderClock {
 public:
  explicit ReaderClock(const ReaderClockSettings& settings = {}) : settings_(settings) {}

  /// A message stamped `reader_utc_us` by the reader arrived at `arrival_ns`. Returns the
  /// step, in seconds, when the reader's clock stepped; an error for a time past the year 2200,
  /// which no clock set by NTP or by hand gives (and whose nanoseconds would overflow).
  navigation::Result<std::optional<double>> observe(std::uint64_t reader_utc_us,
                                                    std::int64_t arrival_ns);
  /// The host time of a read the reader stamped `reader_utc_us`, in a message that arrived at
  /// `arrival_ns`; an error when there is no offset yet, the time is past the year 2200, the
  /// last message disagreed with the offset and awaits confirmation, or the read is older than
  /// max_age_s or after its own arrival.
  navigation::Result<std::int64_t> toHost(std::uint64_t reader_utc_us,
                                          std::int64_t arrival_ns) const;
  /// The offset, host minus reader, ns; nullopt before the first message.
  std::optional<std::int64_t> offset_ns() const;

 private:
  /// Messages in a row above the offset that make a step back.
  static constexpr std::size_t kConfirmations = 3;
  struct Bound {
    std::int64_t arrival_ns;
    std::int64_t offset_ns;
  };
  void keep(const Bound& bound);
  ReaderClockSettings settings_;
  std::deque<Bound> bounds_;     ///< ascending offsets: the front is the least of the window
  std::vector<Bound> suspects_;  ///< bounds above the offset by more than jump_s, in a row
};

}  // namespace monorail::adapters
