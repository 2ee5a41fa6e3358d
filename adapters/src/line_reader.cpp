#include "monorail/adapters/line_reader.hpp"

#include <cerrno>
#include <cstring>

#include "monorail/adapters/csv.hpp"

namespace monorail::adapters {

namespace {
constexpr std::size_t kChunkBytes = 1 << 20;
}

navigation::Result<LineReader> LineReader::open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    return navigation::Error{path + ": cannot open for reading: " + std::strerror(errno)};
  }
  return LineReader(path, file);
}

LineReader::LineReader(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}

bool LineReader::refill() {
  // Keep the unfinished line at the front and append the next chunk after it.
  buffer_.erase(0, position_);
  position_ = 0;
  const std::size_t kept = buffer_.size();
  buffer_.resize(kept + kChunkBytes);
  const std::size_t got = std::fread(buffer_.data() + kept, 1, kChunkBytes, file_.get());
  buffer_.resize(kept + got);
  if (got < kChunkBytes) {
    if (std::ferror(file_.get()) != 0) {
      read_error_ =
          path_ + ":" + std::to_string(line_number_ + 1) + ": read failed: " + std::strerror(errno);
    }
    end_of_file_ = true;
  }
  return got > 0;
}

bool LineReader::next(std::string_view& line) {
  while (true) {
    const std::size_t newline = buffer_.find('\n', position_);
    if (newline != std::string::npos) {
      line = std::string_view(buffer_).substr(position_, newline - position_);
      position_ = newline + 1;
      break;
    }
    if (end_of_file_ || !refill()) {
      if (position_ >= buffer_.size() || !read_error_.empty()) {
        return false;
      }
      // A last line without a newline still counts.
      line = std::string_view(buffer_).substr(position_);
      position_ = buffer_.size();
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') {
    line.remove_suffix(1);
  }
  ++line_number_;
  return true;
}

navigation::Result<LineReader> openPastHeader(const std::string& path, std::string_view header) {
  navigation::Result<LineReader> lines = LineReader::open(path);
  if (!lines) return lines.error();
  std::string_view line;
  while (lines.value().next(line)) {
    if (isBlankOrComment(line)) continue;
    if (line != header) {
      return navigation::Error{path + ":" + std::to_string(lines.value().lineNumber()) +
                               ": expected the header '" + std::string(header) + "', got " +
                               quoteField(line)};
    }
    return lines;
  }
  if (!lines.value().readError().empty()) return navigation::Error{lines.value().readError()};
  return navigation::Error{path + ": empty file; expected the header '" + std::string(header) +
                           "'"};
}

}  // namespace monorail::adapters
