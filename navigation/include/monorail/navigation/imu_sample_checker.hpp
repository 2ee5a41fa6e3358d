#pragma once
// The input edge of the navigation: rejects samples that would corrupt the state.
#include <cstdint>
#include <optional>
#include <string>

#include "monorail/navigation/imu_sample.hpp"

namespace monorail::navigation {

enum class ImuFault {
  kNonFinite,          ///< NaN or infinite value
  kTimeNotIncreasing,  ///< time equal to or before the previous accepted sample
  kGap,                ///< interval longer than the allowed number of sample periods
  kOutOfRange,         ///< rate or specific force beyond the sensor's physical range
};

const char* toString(ImuFault fault);

struct ImuRejection {
  ImuFault fault;
  std::string detail;  ///< what was expected and what came
};

struct ImuCheckLimits {
  double max_gap_periods = 1.5;  ///< an interval over this many periods is a gap
  double max_rate_radps = 20.0;  ///< beyond any crane's motion, within a FOG's range
  double max_specific_force_mps2 = 200.0;
};

/// Accepts a sample only when it is finite, in range and follows the previous accepted one by
/// about one sample period. The period is given or learnt from the first two samples.
class ImuSampleChecker {
 public:
  explicit ImuSampleChecker(const ImuCheckLimits& limits = {},
                            std::optional<std::int64_t> sample_period_ns = std::nullopt);

  /// nullopt when the sample is accepted (and becomes the new reference), else why not.
  std::optional<ImuRejection> check(const ImuSample& sample);
  std::optional<std::int64_t> samplePeriod_ns() const { return period_ns_; }
  /// The last accepted sample's time.
  std::optional<std::int64_t> lastTime_ns() const { return last_t_ns_; }

  /// Its state, for a checkpoint (state_archive.hpp): what its configuration does not give.
  template <typename Archive>
  void archive(Archive& a) {
    a(period_ns_, last_t_ns_);
    a.require(!period_ns_ || *period_ns_ > 0, "the sample checker's period");
  }

 private:
  ImuCheckLimits limits_;
  std::optional<std::int64_t> period_ns_;
  std::optional<std::int64_t> last_t_ns_;
};

}  // namespace monorail::navigation
