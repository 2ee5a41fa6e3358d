#pragma once
// Drive files, crane control's DriveState as rows: header
// t,encoder_count,wheel_speed_mps,brake,mode,commanded_speed_mps,fault_flags; t in seconds of
// the IMU's clock (the encoder's latch); encoder_count the cumulative 32-bit count, or empty
// where the drive reports wheel_speed_mps instead (m/s; else empty); brake released, applied or
// fault; mode stopped, manual or automatic; commanded_speed_mps in m/s; fault_flags the
// DriveState's DRIVE_FAULT_* bits as a whole number. '#' starts a comment; rows in time order.
#include <optional>
#include <string>

#include "monorail/adapters/line_reader.hpp"
#include "monorail/navigation/drive_reading.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

inline constexpr const char* kDriveCsvHeader =
    "t,encoder_count,wheel_speed_mps,brake,mode,commanded_speed_mps,fault_flags";

/// One reading as a row of the file, without the line's end.
void appendDriveRow(std::string& row, const navigation::DriveReading& reading);

class DriveCsvReader {
 public:
  /// Opens the file and checks its header.
  static navigation::Result<DriveCsvReader> open(const std::string& path);
  /// The next reading, nullopt at the end, or an error naming file, line and column: a bad
  /// number or name, both a count and a speed, or a time not after the row above. A row with
  /// neither is a drive that reports its brakes only.
  navigation::Result<std::optional<navigation::DriveReading>> next();
  std::string where() const;

 private:
  explicit DriveCsvReader(LineReader lines) : lines_(std::move(lines)) {}
  LineReader lines_;
  std::optional<std::int64_t> last_t_ns_;
};

}  // namespace monorail::adapters
