#include "monorail/adapters/imu_csv.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace monorail::adapters {

namespace {
constexpr std::size_t kImuColumns = 7;
constexpr std::array<const char*, kImuColumns> kImuColumnNames{
    "t", "dtheta_x", "dtheta_y", "dtheta_z", "dv_x", "dv_y", "dv_z"};
/// Times beyond this many seconds do not fit in int64 nanoseconds (the message says 9.2e9).
constexpr double kMaxTime_s = 9.2e9;
}  // namespace

navigation::Result<ImuCsvReader> ImuCsvReader::open(const std::string& path) {
  navigation::Result<LineReader> lines = openPastHeader(path, kImuCsvHeader);
  if (!lines) return lines.error();
  return ImuCsvReader(std::move(lines).value());
}

std::string ImuCsvReader::where() const {
  return lines_.path() + ":" + std::to_string(lines_.lineNumber());
}

navigation::Result<std::optional<navigation::ImuSample>> ImuCsvReader::next() {
  std::string_view line;
  while (lines_.next(line)) {
    if (isBlankOrComment(line)) {
      continue;
    }
    std::array<double, kImuColumns> values{};
    if (auto parsed = parseNumericRecord(line, values, kImuColumnNames, where()); !parsed) {
      return parsed.error();
    }
    if (std::abs(values[0]) > kMaxTime_s) {
      std::string got;
      appendDouble(got, values[0]);
      return navigation::Error{where() + ": column 1 (t): expected a time within +-9.2e9 s, got " +
                               got};
    }
    navigation::ImuSample sample;
    sample.t_ns = std::llround(values[0] * navigation::kNanosecondsPerSecond);
    sample.dtheta_b = {values[1], values[2], values[3]};
    sample.dv_b = {values[4], values[5], values[6]};
    return std::optional<navigation::ImuSample>(sample);
  }
  if (!lines_.readError().empty()) {
    return navigation::Error{lines_.readError()};
  }
  return std::optional<navigation::ImuSample>();
}

navigation::Result<ImuCsvWriter> ImuCsvWriter::create(const std::string& path) {
  auto file = CsvFileWriter::create(path, kImuCsvHeader);
  if (!file) {
    return file.error();
  }
  return ImuCsvWriter(std::move(file).value());
}

void ImuCsvWriter::write(const navigation::ImuSample& sample) {
  std::string& row = file_->row();
  appendSecondsFromNanoseconds(row, sample.t_ns);
  for (const Eigen::Vector3d* vector : {&sample.dtheta_b, &sample.dv_b}) {
    for (int axis = 0; axis < 3; ++axis) {
      row.push_back(',');
      appendDouble(row, (*vector)(axis));
    }
  }
  file_->endRow();
}

}  // namespace monorail::adapters
