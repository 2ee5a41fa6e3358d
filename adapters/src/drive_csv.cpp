#include "monorail/adapters/drive_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "monorail/adapters/csv.hpp"

namespace monorail::adapters {

namespace {

constexpr std::size_t kDriveColumns = 7;
constexpr double kMaxTime_s = 9.2e9;  ///< int64 nanoseconds
constexpr double kMaxSpeed_mps = 100.0;

const char* brakeName(navigation::BrakeState brake) {
  switch (brake) {
    case navigation::BrakeState::kReleased:
      return "released";
    case navigation::BrakeState::kApplied:
      return "applied";
    case navigation::BrakeState::kFault:
      return "fault";
  }
  return "fault";
}

const char* modeName(navigation::DriveMode mode) {
  switch (mode) {
    case navigation::DriveMode::kStopped:
      return "stopped";
    case navigation::DriveMode::kManual:
      return "manual";
    case navigation::DriveMode::kAutomatic:
      return "automatic";
  }
  return "stopped";
}

std::string columnError(const std::string& at, int column, const char* name, const char* expected,
                        std::string_view field) {
  return at + ": column " + std::to_string(column) + " (" + name + "): expected " + expected +
         ", got " + quoteField(field);
}

/// A whole number in [0, max] from its decimal digits, blanks around allowed.
std::optional<std::uint64_t> wholeNumber(std::string_view field, std::uint64_t max) {
  while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
  while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || error != std::errc() || end != field.data() + field.size() || value > max) {
    return std::nullopt;
  }
  return value;
}

}  // namespace

void appendDriveRow(std::string& row, const navigation::DriveReading& reading) {
  appendSecondsFromNanoseconds(row, reading.t_ns);
  row += ',';
  if (reading.encoder_count) row += std::to_string(*reading.encoder_count);
  row += ',';
  if (reading.wheel_speed_mps) appendDouble(row, *reading.wheel_speed_mps);
  row += std::string(",") + brakeName(reading.brake) + "," + modeName(reading.mode) + ",";
  appendDouble(row, reading.commanded_speed_mps);
  row += "," + std::to_string(reading.fault_flags);
}

navigation::Result<DriveCsvReader> DriveCsvReader::open(const std::string& path) {
  navigation::Result<LineReader> lines = openPastHeader(path, kDriveCsvHeader);
  if (!lines) return lines.error();
  return DriveCsvReader(std::move(lines).value());
}

std::string DriveCsvReader::where() const {
  return lines_.path() + ":" + std::to_string(lines_.lineNumber());
}

navigation::Result<std::optional<navigation::DriveReading>> DriveCsvReader::next() {
  std::string_view line;
  while (lines_.next(line)) {
    if (isBlankOrComment(line)) continue;
    const std::string at = where();
    std::array<std::string_view, kDriveColumns> f;
    const std::size_t count = splitFields(line, f);
    if (count != kDriveColumns) {
      return navigation::Error{at + ": expected 7 comma-separated fields (" + kDriveCsvHeader +
                               "), got " + std::to_string(count)};
    }
    navigation::DriveReading reading;
    const auto t = parseFiniteDouble(f[0]);
    if (!t || std::abs(*t) > kMaxTime_s) {
      return navigation::Error{columnError(at, 1, "t", "a time within +-9.2e9 s", f[0])};
    }
    reading.t_ns = std::llround(*t * 1e9);
    if (!f[1].empty()) {
      const auto counted = wholeNumber(f[1], 0xFFFFFFFFULL);
      if (!counted) {
        return navigation::Error{
            columnError(at, 2, "encoder_count", "a whole number in [0, 4294967295]", f[1])};
      }
      reading.encoder_count = static_cast<std::uint32_t>(*counted);
    }
    if (!f[2].empty()) {
      const auto speed = parseFiniteDouble(f[2]);
      if (!speed || std::abs(*speed) > kMaxSpeed_mps) {
        return navigation::Error{
            columnError(at, 3, "wheel_speed_mps", "a speed within +-100 m/s", f[2])};
      }
      reading.wheel_speed_mps = *speed;
    }
    if (reading.encoder_count && reading.wheel_speed_mps) {
      return navigation::Error{at +
                               ": columns 2 and 3: expected an encoder count or a wheel "
                               "speed, got both"};
    }
    if (f[3] == "released") {
      reading.brake = navigation::BrakeState::kReleased;
    } else if (f[3] == "applied") {
      reading.brake = navigation::BrakeState::kApplied;
    } else if (f[3] == "fault") {
      reading.brake = navigation::BrakeState::kFault;
    } else {
      return navigation::Error{columnError(at, 4, "brake", "released, applied or fault", f[3])};
    }
    if (f[4] == "stopped") {
      reading.mode = navigation::DriveMode::kStopped;
    } else if (f[4] == "manual") {
      reading.mode = navigation::DriveMode::kManual;
    } else if (f[4] == "automatic") {
      reading.mode = navigation::DriveMode::kAutomatic;
    } else {
      return navigation::Error{columnError(at, 5, "mode", "stopped, manual or automatic", f[4])};
    }
    const auto commanded = parseFiniteDouble(f[5]);
    if (!commanded || std::abs(*commanded) > kMaxSpeed_mps) {
      return navigation::Error{
          columnError(at, 6, "commanded_speed_mps", "a speed within +-100 m/s", f[5])};
    }
    reading.commanded_speed_mps = *commanded;
    const auto flags = wholeNumber(f[6], 0xFFFFFFFFULL);
    if (!flags) {
      return navigation::Error{
          columnError(at, 7, "fault_flags", "a whole number in [0, 4294967295]", f[6])};
    }
    reading.fault_flags = static_cast<std::uint32_t>(*flags);
    if (last_t_ns_ && reading.t_ns <= *last_t_ns_) {
      return navigation::Error{at + ": column 1 (t): expected a time after the row above's " +
                               std::to_string(*last_t_ns_ * 1e-9) + " s, got " + std::string(f[0])};
    }
    last_t_ns_ = reading.t_ns;
    return std::optional<navigation::DriveReading>(reading);
  }
  if (!lines_.readError().empty()) return navigation::Error{lines_.readError()};
  return std::optional<navigation::DriveReading>();
}

}  // namespace monorail::adapters
