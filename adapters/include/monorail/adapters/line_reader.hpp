#pragma once
// Reads a text file line by line in large chunks, counting lines for error messages.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

class LineReader {
 public:
  static navigation::Result<LineReader> open(const std::string& path);

  /// The next line without its end-of-line characters; nullopt-like false at the end.
  /// A read error is reported by error() afterwards.
  bool next(std::string_view& line);
  /// 1-based number of the line last returned.
  std::size_t lineNumber() const { return line_number_; }
  const std::string& path() const { return path_; }
  /// Set when reading failed part-way (the file is then truncated from the caller's view).
  const std::string& readError() const { return read_error_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  LineReader(std::string path, std::FILE* file);
  bool refill();

  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string buffer_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
  bool end_of_file_ = false;
  std::string read_error_;
};

/// Opens a CSV file and reads past its header, which must be `header` (blank and '#' lines
/// before it skipped); the error names the file, and the line of a wrong header.
navigation::Result<LineReader> openPastHeader(const std::string& path, std::string_view header);

}  // namespace monorail::adapters
