#include "monorail/adapters/rfid_csv.hpp"

#include <array>
#include <cmath>

#include "monorail/adapters/csv.hpp"

namespace monorail::adapters {

namespace {
constexpr std::size_t kRfidColumns = 5;
constexpr double kMaxTime_s = 9.2e9;  ///< int64 nanoseconds
constexpr double kMaxId = 1e9;

navigation::Result<double> number(std::string_view field, int column, const char* name,
                                  const std::string& where) {
  const auto value = parseFiniteDouble(field);
  if (!value) {
    return navigation::Error{where + ": column " + std::to_string(column) + " (" + name +
                             "): expected a finite number, got " + quoteField(field)};
  }
  return *value;
}

navigation::Result<int> identifier(std::string_view field, int column, const char* name,
                                   const std::string& where) {
  const auto value = number(field, column, name, where);
  if (!value) return value.error();
  if (value.value() != std::floor(value.value()) || value.value() < 0.0 || value.value() > kMaxId) {
    return navigation::Error{where + ": column " + std::to_string(column) + " (" + name +
                             "): expected a whole number in [0, 1e9], got " + quoteField(field)};
  }
  return static_cast<int>(value.value());
}
}  // namespace

navigation::Result<RfidCsvReader> RfidCsvReader::open(const std::string& path) {
  navigation::Result<LineReader> lines = openPastHeader(path, kRfidCsvHeader);
  if (!lines) return lines.error();
  return RfidCsvReader(std::move(lines).value());
}

std::string RfidCsvReader::where() const {
  return lines_.path() + ":" + std::to_string(lines_.lineNumber());
}

navigation::Result<std::optional<navigation::RfidRead>> RfidCsvReader::next() {
  std::string_view line;
  while (lines_.next(line)) {
    if (isBlankOrComment(line)) continue;
    const std::string at = where();
    std::array<std::string_view, kRfidColumns> fields;
    const std::size_t count = splitFields(line, fields);
    if (count != kRfidColumns) {
      return navigation::Error{at + ": expected 5 comma-separated fields (" + kRfidCsvHeader +
                               "), got " + std::to_string(count)};
    }
    const auto t = number(fields[0], 1, "t", at);
    if (!t) return t.error();
    if (std::abs(t.value()) > kMaxTime_s) {
      return navigation::Error{at + ": column 1 (t): expected a time within +-9.2e9 s, got " +
                               quoteField(fields[0])};
    }
    const auto reader_id = identifier(fields[1], 2, "reader_id", at);
    if (!reader_id) return reader_id.error();
    if (!isEpc(fields[2])) {
      return navigation::Error{
          at +
          ": column 3 (epc): expected hexadecimal digits in whole 16-bit words, "
          "got " +
          quoteField(fields[2])};
    }
    const auto antenna = identifier(fields[3], 4, "antenna", at);
    if (!antenna) return antenna.error();
    const auto rssi = number(fields[4], 5, "rssi_dbm", at);
    if (!rssi) return rssi.error();
    navigation::RfidRead read{std::llround(t.value() * 1e9), reader_id.value(),
                              std::string(fields[2]), antenna.value(), rssi.value()};
    if (last_t_ns_ && read.t_ns < *last_t_ns_) {
      return navigation::Error{at + ": column 1 (t): time goes backwards, " +
                               std::string(fields[0]) + " s after a read at " +
                               std::to_string(*last_t_ns_ * 1e-9) + " s"};
    }
    last_t_ns_ = read.t_ns;
    return std::optional<navigation::RfidRead>(std::move(read));
  }
  if (!lines_.readError().empty()) return navigation::Error{lines_.readError()};
  return std::optional<navigation::RfidRead>();
}

}  // namespace monorail::adapters
