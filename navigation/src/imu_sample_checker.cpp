#include "monorail/navigation/imu_sample_checker.hpp"

#include <cmath>

namespace monorail::navigation {

const char* toString(ImuFault fault) {
  switch (fault) {
    case ImuFault::kNonFinite:
      return "non-finite value";
    case ImuFault::kTimeNotIncreasing:
      return "time not increasing";
    case ImuFault::kGap:
      return "gap in the samples";
    case ImuFault::kOutOfRange:
      return "value out of range";
  }
  return "unknown fault";
}

ImuSampleChecker::ImuSampleChecker(const ImuCheckLimits& limits,
                                   std::optional<std::int64_t> sample_period_ns)
    : limits_(limits), period_ns_(sample_period_ns) {}

std::optional<ImuRejection> ImuSampleChecker::check(const ImuSample& sample) {
  if (!sample.dtheta_b.allFinite() || !sample.dv_b.allFinite()) {
    return ImuRejection{ImuFault::kNonFinite, "expected finite increments"};
  }
  if (last_t_ns_ && sample.t_ns <= *last_t_ns_) {
    return ImuRejection{ImuFault::kTimeNotIncreasing,
                        "expected a time after " + std::to_string(*last_t_ns_) + " ns, got " +
                            std::to_string(sample.t_ns) + " ns"};
  }
  std::optional<std::int64_t> interval_ns;
  if (last_t_ns_) {
    if (!timesWithin(sample.t_ns, *last_t_ns_, kStateSpan_ns)) {
      return ImuRejection{ImuFault::kGap, "an interval of more than an hour, from " +
                                              std::to_string(*last_t_ns_) + " ns to " +
                                              std::to_string(sample.t_ns) + " ns"};
    }
    interval_ns = sample.t_ns - *last_t_ns_;
    if (period_ns_ && static_cast<double>(*interval_ns) >
                          limits_.max_gap_periods * static_cast<double>(*period_ns_)) {
      return ImuRejection{ImuFault::kGap,
                          "interval of " + std::to_string(*interval_ns) + " ns exceeds " +
                              std::to_string(limits_.max_gap_periods) + " sample periods of " +
                              std::to_string(*period_ns_) + " ns"};
    }
  }
  // The range is judged over the nominal period; before it is known, over this interval.
  if (const auto reference_ns = period_ns_ ? period_ns_ : interval_ns) {
    const double dt_s = secondsFromNanoseconds(*reference_ns);
    if (sample.dtheta_b.norm() > limits_.max_rate_radps * dt_s ||
        sample.dv_b.norm() > limits_.max_specific_force_mps2 * dt_s) {
      return ImuRejection{ImuFault::kOutOfRange,
                          "expected a rate within " + std::to_string(limits_.max_rate_radps) +
                              " rad/s and a specific force within " +
                              std::to_string(limits_.max_specific_force_mps2) + " m/s^2"};
    }
  }
  if (!period_ns_ && interval_ns) {
    period_ns_ = interval_ns;
  }
  last_t_ns_ = sample.t_ns;
  return std::nullopt;
}

}  // namespace monorail::navigation
