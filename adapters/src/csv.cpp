#include "monorail/adapters/csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace monorail::adapters {

namespace {
constexpr std::size_t kFlushBytes = 1 << 20;
constexpr std::size_t kQuotedFieldMax = 40;

std::string_view trimBlanks(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}
}  // namespace

std::size_t splitFields(std::string_view line, std::span<std::string_view> fields) {
  std::size_t count = 0;
  while (true) {
    const std::size_t comma = line.find(',');
    if (count < fields.size()) {
      fields[count] = trimBlanks(line.substr(0, comma));
    }
    ++count;
    if (comma == std::string_view::npos) {
      return count;
    }
    line.remove_prefix(comma + 1);
  }
}

std::optional<double> parseFiniteDouble(std::string_view field) {
  // from_chars takes no leading '+'; accept it as people write it.
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
  }
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  if (field.empty() || error != std::errc() || stop != end || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

navigation::Result<navigation::Success> parseNumericRecord(std::string_view line,
                                                           std::span<double> values,
                                                           std::span<const char* const> names,
                                                           const std::string& where) {
  constexpr std::size_t kMaxColumns = 16;
  std::array<std::string_view, kMaxColumns> fields;
  const std::size_t count = splitFields(line, fields);
  if (count != values.size()) {
    return navigation::Error{where + ": expected " + std::to_string(values.size()) +
                             " comma-separated fields, got " + std::to_string(count)};
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::optional<double> value = parseFiniteDouble(fields[i]);
    if (!value) {
      const std::string column =
          i < names.size() ? " (" + std::string(names[i]) + ")" : std::string();
      return navigation::Error{where + ": column " + std::to_string(i + 1) + column +
                               ": expected a finite number, got " + quoteField(fields[i])};
    }
    values[i] = *value;
  }
  return navigation::Success{};
}

bool isEpc(std::string_view field) {
  return field.size() >= 4 && field.size() <= 64 && field.size() % 4 == 0 &&
         std::all_of(field.begin(), field.end(),
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
}

std::string quoteField(std::string_view field) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
  std::string quoted(1, '\'');
  quoted.append(field.substr(0, kQuotedFieldMax));
  if (field.size() > kQuotedFieldMax) {
    quoted.append("...");
  }
  quoted.push_back('\'');
  return quoted;
}

bool isBlankOrComment(std::string_view line) {
  const std::string_view trimmed = trimBlanks(line);
  return trimmed.empty() || trimmed.front() == '#';
}

void appendDouble(std::string& out, double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  out.append(text, result.ptr);
}

void appendFields(std::string& out, std::initializer_list<double> values) {
  for (const double value : values) {
    out.push_back(',');
    appendDouble(out, value);
  }
}

void appendSecondsFromNanoseconds(std::string& out, long long t_ns) {
  if (t_ns < 0) {
    out.push_back('-');
  }
  const unsigned long long magnitude = t_ns < 0 ? 0ULL - static_cast<unsigned long long>(t_ns)
                                                : static_cast<unsigned long long>(t_ns);
  out += std::to_string(magnitude / 1000000000ULL);
  unsigned long long fraction = magnitude % 1000000000ULL;
  if (fraction == 0) {
    return;
  }
  char digits[10] = "000000000";
  for (int i = 8; i >= 0; --i, fraction /= 10) {
    digits[i] = static_cast<char>('0' + fraction % 10);
  }
  int length = 9;
  while (digits[length - 1] == '0') --length;
  out.push_back('.');
  out.append(digits, static_cast<std::size_t>(length));
}

navigation::Result<std::unique_ptr<CsvFileWriter>> CsvFileWriter::create(
    const std::string& path, const std::string& header) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    return navigation::Error{path + ": cannot open for writing: " + std::strerror(errno)};
  }
  std::unique_ptr<CsvFileWriter> writer(new CsvFileWriter(path, file));
  writer->row() += header;
  writer->endRow();
  return writer;
}

CsvFileWriter::~CsvFileWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
}

void CsvFileWriter::endRow() {
  buffer_.push_back('\n');
  if (buffer_.size() >= kFlushBytes) {
    flush();
  }
}

void CsvFileWriter::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    write_failed_ = true;
  }
  buffer_.clear();
}

navigation::Result<navigation::Success> CsvFileWriter::close() {
  if (file_ == nullptr) {
    return navigation::Error{path_ + ": already closed"};
  }
  flush();
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (write_failed_ || close_failed) {
    return navigation::Error{path_ + ": write failed: " + std::strerror(errno)};
  }
  return navigation::Success{};
}

}  // namespace monorail::adapters
