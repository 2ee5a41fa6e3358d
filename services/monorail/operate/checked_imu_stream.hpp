#pragma once
// Checked samples from an IMU file: each is parsed, then judged by the sample checker (finite,
// time increasing, no gap), and a failure names the file and line.
#include <optional>
#include <string>

#include "monorail/adapters/imu_csv.hpp"
#include "monorail/navigation/imu_sample_checker.hpp"

namespace monorail::tool {

class CheckedImuStream {
 public:
  explicit CheckedImuStream(adapters::ImuCsvReader reader) : reader_(std::move(reader)) {}

  navigation::Result<std::optional<navigation::ImuSample>> next() {
    auto sample = reader_.next();
    if (!sample || !sample.value()) {
      return sample;
    }
    if (const auto rejection = checker_.check(*sample.value())) {
      return navigation::Error{reader_.where() + ": " + navigation::toString(rejection->fault) +
                               ": " + rejection->detail};
    }
    return sample;
  }
  std::string where() const { return reader_.where(); }

 private:
  adapters::ImuCsvReader reader_;
  navigation::ImuSampleChecker checker_;
};

}  // namespace monorail::tool
