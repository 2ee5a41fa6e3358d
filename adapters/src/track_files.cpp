#include "monorail/adapters/track_files.hpp"

#include <algorithm>
#include <array>
#include <numbers>
#include <optional>
#include <vector>

#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/line_reader.hpp"

namespace monorail::adapters {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// Opens a CSV file and checks its header against the accepted ones; returns which matched.
navigation::Result<std::size_t> openWithHeader(LineReader& lines,
                                               std::initializer_list<const char*> headers) {
  std::string_view line;
  while (lines.next(line)) {
    if (isBlankOrComment(line)) continue;
    std::size_t index = 0;
    for (const char* header : headers) {
      if (line == header) return index;
      ++index;
    }
    return navigation::Error{lines.path() + ":" + std::to_string(lines.lineNumber()) +
                             ": expected the header '" + *headers.begin() + "', got " +
                             quoteField(line)};
  }
  return navigation::Error{lines.path() + ": empty file; expected the header '" + *headers.begin() +
                           "'"};
}

/// "vertex 12: ..." or "tag 3 (...): ..." from the track map becomes "file:line: ...".
navigation::Error located(const navigation::Error& error, const std::string& track_path,
                          const std::vector<std::size_t>& vertex_lines,
                          const std::string& tags_path, const std::vector<std::size_t>& tag_lines) {
  const std::string& message = error.message;
  const auto record =
      [&](const char* prefix, const std::string& path,
          const std::vector<std::size_t>& lines) -> std::optional<navigation::Error> {
    const std::string p(prefix);
    if (message.rfind(p, 0) != 0) return std::nullopt;
    const std::size_t index = std::stoul(message.substr(p.size()));
    return navigation::Error{path + ":" + std::to_string(lines.at(index)) + ": " + message};
  };
  if (auto e = record("vertex ", track_path, vertex_lines)) return *e;
  if (auto e = record("tag ", tags_path, tag_lines)) return *e;
  return navigation::Error{track_path + ": " + message};
}

}  // namespace

navigation::Result<navigation::TrackMap> loadTrackMap(const std::string& track_path,
                                                      const std::string& tags_path,
                                                      double default_sigma_m) {
  auto track = LineReader::open(track_path);
  if (!track) return track.error();
  if (auto header = openWithHeader(track.value(), {kTrackCsvHeader}); !header)
    return header.error();
  std::vector<navigation::TrackVertex> vertices;
  std::vector<std::size_t> vertex_lines;
  constexpr std::array<const char*, 4> kTrackColumns{"chainage_m", "lat_deg", "lon_deg", "h_m"};
  std::string_view line;
  while (track.value().next(line)) {
    if (isBlankOrComment(line)) continue;
    const std::string where = track_path + ":" + std::to_string(track.value().lineNumber());
    std::array<double, 4> values{};
    if (auto parsed = parseNumericRecord(line, values, kTrackColumns, where); !parsed) {
      return parsed.error();
    }
    vertices.push_back({values[0], navigation::Geodetic{values[1] * kRadPerDeg,
                                                        values[2] * kRadPerDeg, values[3]}});
    vertex_lines.push_back(track.value().lineNumber());
  }
  if (!track.value().readError().empty()) return navigation::Error{track.value().readError()};

  auto tags_file = LineReader::open(tags_path);
  if (!tags_file) return tags_file.error();
  auto header = openWithHeader(tags_file.value(), {kTagsCsvHeader, kTagsWithSigmaCsvHeader});
  if (!header) return header.error();
  const std::size_t columns = header.value() == 0 ? 2 : 3;
  std::vector<navigation::SurveyedTag> tags;
  std::vector<std::size_t> tag_lines;
  while (tags_file.value().next(line)) {
    if (isBlankOrComment(line)) continue;
    const std::string where = tags_path + ":" + std::to_string(tags_file.value().lineNumber());
    std::array<std::string_view, 3> fields;
    const std::size_t count = splitFields(line, fields);
    if (count != columns) {
      return navigation::Error{where + ": expected " + std::to_string(columns) +
                               " comma-separated fields, got " + std::to_string(count)};
    }
    if (!isEpc(fields[0])) {
      return navigation::Error{where +
                               ": column 1 (epc): expected hexadecimal digits in whole 16-bit "
                               "words, got " +
                               quoteField(fields[0])};
    }
    navigation::SurveyedTag tag{std::string(fields[0]), 0.0, default_sigma_m};
    const auto chainage = parseFiniteDouble(fields[1]);
    if (!chainage) {
      return navigation::Error{where + ": column 2 (chainage_m): expected a finite number, got " +
                               quoteField(fields[1])};
    }
    tag.chainage_m = *chainage;
    if (columns == 3) {
      const auto sigma = parseFiniteDouble(fields[2]);
      if (!sigma) {
        return navigation::Error{where + ": column 3 (sigma_m): expected a finite number, got " +
                                 quoteField(fields[2])};
      }
      tag.sigma_m = *sigma;
    }
    tags.push_back(tag);
    tag_lines.push_back(tags_file.value().lineNumber());
  }
  if (!tags_file.value().readError().empty())
    return navigation::Error{tags_file.value().readError()};

  auto map = navigation::TrackMap::build(std::move(vertices), std::move(tags));
  if (!map) return located(map.error(), track_path, vertex_lines, tags_path, tag_lines);
  return map;
}

navigation::Result<navigation::Success> writeTrackMap(
    const std::string& track_path, const std::string& tags_path,
    const std::vector<navigation::TrackVertex>& vertices,
    const std::vector<navigation::SurveyedTag>& tags) {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  auto track = CsvFileWriter::create(track_path, kTrackCsvHeader);
  if (!track) return track.error();
  for (const navigation::TrackVertex& vertex : vertices) {
    std::string& row = track.value()->row();
    appendDouble(row, vertex.chainage_m);
    appendFields(row, {vertex.position.lat_rad * kDegPerRad, vertex.position.lon_rad * kDegPerRad,
                       vertex.position.h_m});
    track.value()->endRow();
  }
  if (auto closed = track.value()->close(); !closed) return closed;
  auto tag_file = CsvFileWriter::create(tags_path, kTagsWithSigmaCsvHeader);
  if (!tag_file) return tag_file.error();
  for (const navigation::SurveyedTag& tag : tags) {
    std::string& row = tag_file.value()->row();
    row += tag.epc;
    appendFields(row, {tag.chainage_m, tag.sigma_m});
    tag_file.value()->endRow();
  }
  return tag_file.value()->close();
}

}  // namespace monorail::adapters
