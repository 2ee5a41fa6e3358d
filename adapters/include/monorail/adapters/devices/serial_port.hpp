#pragma once
// A serial line in raw mode (termios): 8 data bits, no parity, one stop bit, no flow control,
// no echo, no line discipline; reads wait with a time-out, so that a quiet or vanished device
// is noticed.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "monorail/adapters/devices/file_descriptor.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

/// Whether `baud` is one of the standard rates from 9600 to 921600, else which are.
navigation::Result<navigation::Success> checkBaudRate(int baud);

class SerialPort {
 public:
  /// Opens `path` (a tty, or a symbolic link to one) at `baud`, one of the standard rates
  /// from 9600 to 921600; an error names the path and the reason.
  static navigation::Result<SerialPort> open(const std::string& path, int baud);

  /// Reads what has come, waiting up to `timeout_ms` for the first byte: 0 bytes on a
  /// time-out, an error when the device went away (unplugged, hung up).
  navigation::Result<std::size_t> read(std::span<std::uint8_t> buffer, int timeout_ms);
  /// Bytes the line holds that no read has taken yet.
  std::size_t queuedBytes() const;
  const std::string& path() const { return path_; }

 private:
  SerialPort(std::string path, int descriptor) : path_(std::move(path)), descriptor_(descriptor) {}
  std::string path_;
  FileDescriptor descriptor_;
};

}  // namespace monorail::adapters
