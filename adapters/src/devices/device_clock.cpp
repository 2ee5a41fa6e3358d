#include "monorail/adapters/devices/device_clock.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace monorail::adapters {

DeviceClock::DeviceClock(const DeviceClockSettings& settings, std::uint32_t counter_modulus)
    : settings_(settings),
      modulus_(counter_modulus),
      nominal_period_ns_(1e9 / settings.nominal_rate_hz),
      period_ns_(nominal_period_ns_),
      forgetting_(std::exp(-1.0 / (settings.memory_s * settings.nominal_rate_hz))) {}

void DeviceClock::Fit::add(double index, double arrival_ns, double forgetting) {
  // West's weighted update of mean and co-moments, with the old weights decayed first: stable
  // where sums of squares of large indices would cancel.
  weight = forgetting * weight + 1.0;
  const double index_step = index - mean_index;
  mean_index += index_step / weight;
  mean_arrival_ns += (arrival_ns - mean_arrival_ns) / weight;
  sxx = forgetting * sxx + index_step * (index - mean_index);
  sxy = forgetting * sxy + index_step * (arrival_ns - mean_arrival_ns);
}

navigation::Result<DeviceStamp> DeviceClock::stamp(std::uint32_t counter, std::int64_t arrival_ns) {
  if (counter >= modulus_) {
    return navigation::Error{"sample counter " + std::to_string(counter) + " beyond its range 0.." +
                             std::to_string(modulus_ - 1)};
  }
  DeviceStamp stamp;
  const double elapsed = static_cast<double>(arrival_ns - last_arrival_ns_) / period_ns_;
  if (!stream_started_ || elapsed > modulus_ / 2.0) {
    // A first frame, or one after so long that the counter may have wrapped any number of
    // times (or the device restarted): a new stream, what was lost told by the time.
    if (stream_started_)
      stamp.missed = static_cast<std::uint64_t>(std::max(0.0, std::round(elapsed) - 1));
    startStream(arrival_ns);
    stamp.new_stream = true;
  } else {
    const std::uint64_t step = (counter + modulus_ - last_counter_) % modulus_;
    if (step == 0) {
      return navigation::Error{"sample counter " + std::to_string(counter) +
                               " repeats the last: a duplicate frame"};
    }
    stamp.missed = step - 1;
    stream_index_ += step;
    slewTowardsTheFit(step);
    fit_.add(static_cast<double>(stream_index_),
             static_cast<double>(arrival_ns - stream_origin_ns_),
             std::pow(forgetting_, static_cast<double>(step)));
    refitPeriod();
  }
  last_counter_ = counter;
  last_arrival_ns_ = arrival_ns;
  stamp.t_ns = stream_origin_ns_ + std::llround(last_stamp_ns_);
  return stamp;
}

void DeviceClock::startStream(std::int64_t arrival_ns) {
  stream_started_ = true;
  stream_origin_ns_ = arrival_ns;
  stream_index_ = 0;
  fit_ = Fit{};
  fit_.add(0.0, 0.0, forgetting_);
  last_stamp_ns_ = -settings_.latency_s * 1e9;
}

/// The stamp `step` periods on from the last, moved towards the fitted line by at most the slew.
void DeviceClock::slewTowardsTheFit(std::uint64_t step) {
  const double due_ns = last_stamp_ns_ + static_cast<double>(step) * period_ns_;
  const double index = static_cast<double>(stream_index_);
  const double model_ns =
      fit_.mean_arrival_ns + period_ns_ * (index - fit_.mean_index) - settings_.latency_s * 1e9;
  const double room_ns = settings_.slew_ppm * 1e-6 * static_cast<double>(step) * period_ns_;
  last_stamp_ns_ = due_ns + std::clamp(model_ns - due_ns, -room_ns, room_ns);
}

void DeviceClock::refitPeriod() {
  // sqrt(12 var(index)) is the span of a uniform run of indices with that variance: the
  // samples the fit holds, near enough for a settling test (with the forgetting it levels off
  // at about 3.5 memories).
  const double span = fit_.sxx > 0.0 ? std::sqrt(12.0 * fit_.sxx / fit_.weight) : 0.0;
  if (span * nominal_period_ns_ / 1e9 < settings_.settle_s) return;
  const double tolerance = settings_.rate_tolerance_ppm * 1e-6 * nominal_period_ns_;
  period_ns_ = std::clamp(fit_.sxy / fit_.sxx, nominal_period_ns_ - tolerance,
                          nominal_period_ns_ + tolerance);
}

}  // namespace monorail::adapters
