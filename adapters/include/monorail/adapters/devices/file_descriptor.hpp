#pragma once
// What the device links share: a file descriptor closed when its owner goes, reads that wait
// with a time-out, and the host's monotonic clock that stamps what they read.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

/// CLOCK_MONOTONIC now, ns: the time base a device's samples are stamped in (docs/devices.md).
std::int64_t monotonicNow_ns();

class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int descriptor) : descriptor_(descriptor) {}
  FileDescriptor(FileDescriptor&& other) noexcept
      : descriptor_(std::exchange(other.descriptor_, -1)) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor();
  int get() const { return descriptor_; }

  /// Reads what has come, waiting up to `timeout_ms` for the first byte: 0 bytes on a
  /// time-out or an interruption; an error naming `name` when the other end went away (an end
  /// of file says `ended`).
  navigation::Result<std::size_t> readWithin(std::span<std::uint8_t> buffer, int timeout_ms,
                                             const std::string& name, const char* ended) const;

 private:
  int descriptor_ = -1;
};

}  // namespace monorail::adapters
