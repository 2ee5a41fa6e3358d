#pragma once
// Checked samples from an IMU file: each is parsed, then judged by the sample checker (finite,
// time increasing, no gap), and a failure names the file and line.
#include <optional>
#include <string>

#include "monorail/adapters/imu_csv.hpp"
#include "monorail/core/imu_sample_checker.hpp"

namespace monorail::tool {

class CheckedImuStream {
 public:
  explicit CheckedImuStream(adapters::ImuCsvReader reader) : reader_(std::move(reader)) {}

  core::Result<std::optional<core::ImuSample>> next() {
    auto sample = reader_.next();
    if (!sample || !sample.value()) {
      return sample;
    }
    if (const auto rejection = checker_.check(*sample.value())) {
      return core::Error{reader_.where() + ": " + core::toString(rejection->fault) + ": " +
                         rejection->detail};
    }
    return sample;
  }
  std::string where() const { return reader_.where(); }

 private:
  adapters::ImuCsvReader reader_;
  core::ImuSampleChecker checker_;
};

}  // namespace monorail::tool
