#pragma once
// IMU increment files: header t,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z; t is the end of the
// interval in seconds, increments in rad and m/s in the body frame; '#' starts a comment.
#include <memory>
#include <optional>
#include <string>

#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/line_reader.hpp"
#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

inline constexpr const char* kImuCsvHeader = "t,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z";

class ImuCsvReader {
 public:
  /// Opens the file and checks its header.
  static navigation::Result<ImuCsvReader> open(const std::string& path);

  /// The next sample, nullopt at the end of the file, or an error naming file, line and field.
  navigation::Result<std::optional<navigation::ImuSample>> next();
  /// "file:line" of the record last read, for messages about it.
  std::string where() const;

 private:
  explicit ImuCsvReader(LineReader lines) : lines_(std::move(lines)) {}
  LineReader lines_;
};

class ImuCsvWriter {
 public:
  static navigation::Result<ImuCsvWriter> create(const std::string& path);
  void write(const navigation::ImuSample& sample);
  /// Flushes and closes; reports a failed write.
  navigation::Result<navigation::Success> close() { return file_->close(); }

 private:
  explicit ImuCsvWriter(std::unique_ptr<CsvFileWriter> file) : file_(std::move(file)) {}
  std::unique_ptr<CsvFileWriter> file_;
};

}  // namespace monorail::adapters
