#pragma once
// Strict CSV field handling for numeric files: no quoting, comma separated, surrounding
// blanks allowed.
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

/// Splits `line` at commas into `fields`; returns the number of fields found, which may exceed
/// fields.size() (the extra ones are not stored).
std::size_t splitFields(std::string_view line, std::span<std::string_view> fields);

/// The whole field as a finite double, or nullopt (empty, not a number, trailing characters,
/// NaN or infinity).
std::optional<double> parseFiniteDouble(std::string_view field);

/// Parses a record of exactly values.size() finite numbers into `values`. On failure the error
/// starts with `where` ("file:line") and names the column, by `names` when given.
navigation::Result<navigation::Success> parseNumericRecord(std::string_view line,
                                                           std::span<double> values,
                                                           std::span<const char* const> names,
                                                           const std::string& where);

/// Whether the field is an EPC: hexadecimal digits in whole 16-bit words (96-bit: 24 digits).
bool isEpc(std::string_view field);
/// A field shortened for an error message.
std::string quoteField(std::string_view field);

/// Whether the line is to be skipped: empty, blank or a comment starting with '#'.
bool isBlankOrComment(std::string_view line);

/// Appends the shortest text that reads back as exactly `value`.
void appendDouble(std::string& out, double value);
/// Appends ",v" for each value, each the shortest text that reads back exactly.
void appendFields(std::string& out, std::initializer_list<double> values);
/// Appends a time in ns as exact decimal seconds ("12.345", "-0.01", "3").
void appendSecondsFromNanoseconds(std::string& out, long long t_ns);

/// A buffered file of text rows whose close() reports whether everything reached the disk.
class CsvFileWriter {
 public:
  static navigation::Result<std::unique_ptr<CsvFileWriter>> create(const std::string& path,
                                                                   const std::string& header);
  ~CsvFileWriter();
  CsvFileWriter(const CsvFileWriter&) = delete;
  CsvFileWriter& operator=(const CsvFileWriter&) = delete;
  std::string& row() { return buffer_; }
  /// Ends the row and writes the buffer out when it is large.
  void endRow();
  navigation::Result<navigation::Success> close();

 private:
  CsvFileWriter(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  void flush();
  std::string path_;
  std::FILE* file_;
  std::string buffer_;
  bool write_failed_ = false;
};

}  // namespace monorail::adapters
