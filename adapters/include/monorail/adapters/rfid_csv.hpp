#pragma once
// RFID read files: header t,reader_id,epc,antenna,rssi_dbm; t in seconds of the IMU's clock,
// the EPC as hexadecimal, RSSI in dBm; '#' starts a comment. Reads come in time order.
#include <optional>
#include <string>

#include "monorail/adapters/line_reader.hpp"
#include "monorail/navigation/result.hpp"
#include "monorail/navigation/rfid_read.hpp"

namespace monorail::adapters {

inline constexpr const char* kRfidCsvHeader = "t,reader_id,epc,antenna,rssi_dbm";

class RfidCsvReader {
 public:
  /// Opens the file and checks its header.
  static navigation::Result<RfidCsvReader> open(const std::string& path);
  /// The next read, nullopt at the end, or an error naming file, line and field: a bad number,
  /// a bad EPC, or a time before the read above.
  navigation::Result<std::optional<navigation::RfidRead>> next();
  std::string where() const;

 private:
  explicit RfidCsvReader(LineReader lines) : lines_(std::move(lines)) {}
  LineReader lines_;
  std::optional<std::int64_t> last_t_ns_;
};

}  // namespace monorail::adapters
