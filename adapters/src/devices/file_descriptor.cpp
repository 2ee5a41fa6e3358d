#include "monorail/adapters/devices/file_descriptor.hpp"

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace monorail::adapters {

std::int64_t monotonicNow_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) ::close(descriptor_);
    descriptor_ = std::exchange(other.descriptor_, -1);
  }
  return *this;
}

FileDescriptor::~FileDescriptor() {
  if (descriptor_ >= 0) ::close(descriptor_);
}

navigation::Result<std::size_t> FileDescriptor::readWithin(std::span<std::uint8_t> buffer,
                                                           int timeout_ms, const std::string& name,
                                                           const char* ended) const {
  pollfd waiting{descriptor_, POLLIN, 0};
  const int ready = ::poll(&waiting, 1, timeout_ms);
  if (ready < 0 && errno != EINTR) {
    return navigation::Error{name + ": poll failed: " + std::strerror(errno)};
  }
  if (ready <= 0) return std::size_t{0};
  const ssize_t count = ::read(descriptor_, buffer.data(), buffer.size());
  if (count > 0) return static_cast<std::size_t>(count);
  if (count < 0 && (errno == EAGAIN || errno == EINTR)) return std::size_t{0};
  if (count < 0) return navigation::Error{name + ": gone: " + std::strerror(errno)};
  return navigation::Error{name + ": " + ended};
}

}  // namespace monorail::adapters
