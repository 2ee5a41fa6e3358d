#include "monorail/adapters/nav_csv.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace monorail::adapters {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

void appendTimeAndAttitude(std::string& row, std::int64_t t_ns, const Eigen::Quaterniond& q) {
  appendSecondsFromNanoseconds(row, t_ns);
  appendFields(row, {q.w(), q.x(), q.y(), q.z()});
}

}  // namespace

navigation::Result<NavCsvWriter> NavCsvWriter::create(const std::string& path, const char* header) {
  auto file = CsvFileWriter::create(path, header);
  if (!file) {
    return file.error();
  }
  return NavCsvWriter(std::move(file).value());
}

navigation::Result<NavCsvWriter> NavCsvWriter::createEarth(const std::string& path) {
  return create(path, kEarthNavCsvHeader);
}

navigation::Result<NavCsvWriter> NavCsvWriter::createInertial(const std::string& path) {
  return create(path, kInertialNavCsvHeader);
}

void NavCsvWriter::write(const navigation::EarthNavState& state) {
  std::string& row = file_->row();
  appendTimeAndAttitude(row, state.t_ns, state.q_nb);
  appendFields(row,
               {state.v_n.x(), state.v_n.y(), state.v_n.z(), state.position.lat_rad * kDegPerRad,
                state.position.lon_rad * kDegPerRad, state.position.h_m});
  file_->endRow();
}

void NavCsvWriter::write(const navigation::InertialNavState& state) {
  std::string& row = file_->row();
  appendTimeAndAttitude(row, state.t_ns, state.q_ib);
  appendFields(row, {state.v_i.x(), state.v_i.y(), state.v_i.z(), state.p_i.x(), state.p_i.y(),
                     state.p_i.z()});
  file_->endRow();
}

navigation::Result<NavCsvReader> NavCsvReader::open(const std::string& path) {
  navigation::Result<LineReader> lines = LineReader::open(path);
  if (!lines) {
    return lines.error();
  }
  LineReader reader = std::move(lines).value();
  std::string_view line;
  while (reader.next(line)) {
    if (isBlankOrComment(line)) {
      continue;
    }
    if (line == kEarthNavCsvHeader) {
      return NavCsvReader(std::move(reader), Frame::kEarth, false);
    }
    if (line == kInertialNavCsvHeader) {
      return NavCsvReader(std::move(reader), Frame::kInertial, false);
    }
    if (line == kTruthCsvHeader) {
      return NavCsvReader(std::move(reader), Frame::kEarth, true);
    }
    return navigation::Error{path + ":" + std::to_string(reader.lineNumber()) +
                             ": expected the header '" + kEarthNavCsvHeader + "', '" +
                             kInertialNavCsvHeader + "' or '" + kTruthCsvHeader + "', got " +
                             quoteField(line)};
  }
  return navigation::Error{path + ": empty file; expected a navigation header"};
}

std::string NavCsvReader::where() const {
  return lines_.path() + ":" + std::to_string(lines_.lineNumber());
}

navigation::Result<std::optional<NavCsvReader::Row>> NavCsvReader::next() {
  std::string_view line;
  while (lines_.next(line)) {
    if (isBlankOrComment(line)) {
      continue;
    }
    // Truth rows carry chainage and speed after the time, and position before velocity.
    std::array<double, 13> fields{};
    const std::size_t columns = truth_ ? 13 : 11;
    if (auto parsed = parseNumericRecord(line, std::span(fields.data(), columns), {}, where());
        !parsed) {
      return parsed.error();
    }
    const std::array<double, 11> values =
        truth_ ? std::array<double, 11>{fields[0], fields[3],  fields[4],  fields[5],
                                        fields[6], fields[10], fields[11], fields[12],
                                        fields[7], fields[8],  fields[9]}
               : std::array<double, 11>{fields[0], fields[1], fields[2], fields[3],
                                        fields[4], fields[5], fields[6], fields[7],
                                        fields[8], fields[9], fields[10]};
    Row row;
    row.t_ns = std::llround(values[0] * navigation::kNanosecondsPerSecond);
    row.q_nb = Eigen::Quaterniond(values[1], values[2], values[3], values[4]);
    row.velocity = {values[5], values[6], values[7]};
    row.position = {values[8], values[9], values[10]};
    return std::optional<Row>(row);
  }
  if (!lines_.readError().empty()) {
    return navigation::Error{lines_.readError()};
  }
  return std::optional<Row>();
}

}  // namespace monorail::adapters
