#include "monorail/adapters/devices/reader_clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace monorail::adapters {
namespace {

/// 2200-01-01T00:00:00Z in microseconds since 1970: in nanoseconds still within int64.
constexpr std::uint64_t kLatestReaderUtcUs = 7'258'118'400'000'000;

std::optional<navigation::Error> implausible(std::uint64_t reader_utc_us) {
  if (reader_utc_us <= kLatestReaderUtcUs) return std::nullopt;
  return navigation::Error{"reader time " + std::to_string(reader_utc_us) +
                           " us is past the year 2200: not a clock's"};
}

}  // namespace

navigation::Result<std::optional<double>> ReaderClock::observe(std::uint64_t reader_utc_us,
                                                               std::int64_t arrival_ns) {
  if (const auto error = implausible(reader_utc_us)) return *error;
  const std::int64_t bound_ns = arrival_ns - static_cast<std::int64_t>(reader_utc_us) * 1000;
  const auto current = offset_ns();
  const std::int64_t jump_ns = std::llround(settings_.jump_s * 1e9);
  std::optional<double> step_s;
  if (current && bound_ns < *current - jump_ns) {
    // Below every bound seen: no delay explains it, the reader's clock went forward.
    step_s = static_cast<double>(*current - bound_ns) / 1e9;
    bounds_.clear();
  } else if (current && bound_ns > *current + jump_ns) {
    // Above: a message delayed (a retransmission, a busy host), or the reader's clock set back.
    // Only bounds that stay above, kConfirmations messages in a row, are a step; until then
    // the offset holds and the suspects wait.
    suspects_.push_back({arrival_ns, bound_ns});
    if (suspects_.size() < kConfirmations) return step_s;
    std::int64_t least_ns = bound_ns;
    for (const Bound& suspect : suspects_) least_ns = std::min(least_ns, suspect.offset_ns);
    step_s = static_cast<double>(*current - least_ns) / 1e9;
    bounds_.clear();
    for (const Bound& suspect : suspects_) keep(suspect);
    suspects_.clear();
    return step_s;
  }
  suspects_.clear();
  keep({arrival_ns, bound_ns});
  return step_s;
}

/// Into the window's least bound, kept as a monotonic queue: a new bound makes every larger one
/// before it useless, and bounds leave by age.
void ReaderClock::keep(const Bound& bound) {
  while (!bounds_.empty() && bounds_.back().offset_ns >= bound.offset_ns) bounds_.pop_back();
  bounds_.push_back(bound);
  const std::int64_t oldest_ns = bound.arrival_ns - std::llround(settings_.window_s * 1e9);
  while (bounds_.size() > 1 && bounds_.front().arrival_ns < oldest_ns) bounds_.pop_front();
}

std::optional<std::int64_t> ReaderClock::offset_ns() const {
  if (bounds_.empty()) return std::nullopt;
  return bounds_.front().offset_ns;
}

navigation::Result<std::int64_t> ReaderClock::toHost(std::uint64_t reader_utc_us,
                                                     std::int64_t arrival_ns) const {
  const auto offset = offset_ns();
  if (!offset) return navigation::Error{"no reader time seen yet to map the read's by"};
  if (!suspects_.empty()) {
    return navigation::Error{"the reader's clock is " +
                             std::to_string((suspects_.back().offset_ns - *offset) / 1000) +
                             " us behind its earlier messages: a late message or the clock set "
                             "back, not mapped until " +
                             std::to_string(kConfirmations) + " in a row tell which"};
  }
  if (const auto error = implausible(reader_utc_us)) return *error;
  const std::int64_t host_ns = static_cast<std::int64_t>(reader_utc_us) * 1000 + *offset;
  if (host_ns > arrival_ns) {
    return navigation::Error{"read at reader time " + std::to_string(reader_utc_us) + " us maps " +
                             std::to_string((host_ns - arrival_ns) / 1000) +
                             " us after its report arrived: the reader's clock stepped"};
  }
  if (static_cast<double>(arrival_ns - host_ns) > settings_.max_age_s * 1e9) {
    return navigation::Error{"read at reader time " + std::to_string(reader_utc_us) + " us is " +
                             std::to_string((arrival_ns - host_ns) / 1'000'000) +
                             " ms old on arrival, beyond " + std::to_string(settings_.max_age_s) +
                             " s"};
  }
  return host_ns;
}

}  // namespace monorail::adapters
