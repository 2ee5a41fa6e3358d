#include "monorail/adapters/devices/serial_port.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>

#include <cerrno>
#include <cstring>

namespace monorail::adapters {
namespace {

navigation::Result<speed_t> speedOf(int baud) {
  switch (baud) {
    case 9600:
      return speed_t{B9600};
    case 19200:
      return speed_t{B19200};
    case 38400:
      return speed_t{B38400};
    case 57600:
      return speed_t{B57600};
    case 115200:
      return speed_t{B115200};
    case 230400:
      return speed_t{B230400};
    case 460800:
      return speed_t{B460800};
    case 921600:
      return speed_t{B921600};
    default:
      return navigation::Error{"baud rate " + std::to_string(baud) +
                               " is not one of 9600, 19200, 38400, 57600, 115200, 230400, "
                               "460800, 921600"};
  }
}

navigation::Error systemError(const std::string& path, const std::string& what) {
  return navigation::Error{path + ": " + what + ": " + std::strerror(errno)};
}

}  // namespace

navigation::Result<navigation::Success> checkBaudRate(int baud) {
  if (auto speed = speedOf(baud); !speed) return speed.error();
  return navigation::Success{};
}

navigation::Result<SerialPort> SerialPort::open(const std::string& path, int baud) {
  const auto speed = speedOf(baud);
  if (!speed) return navigation::Error{path + ": " + speed.error().message};
  // O_NOCTTY: the line never becomes the service's controlling terminal, so a hang-up on it
  // cannot signal the service.
  const int descriptor = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (descriptor < 0) return systemError(path, "cannot open");
  SerialPort port(path, descriptor);
  termios settings{};
  if (tcgetattr(descriptor, &settings) != 0) return systemError(path, "not a serial line");
  cfmakeraw(&settings);
  settings.c_cflag |= CLOCAL | CREAD;
  settings.c_cflag &= ~(CSTOPB | CRTSCTS);
  settings.c_cc[VMIN] = 0;
  settings.c_cc[VTIME] = 0;
  if (cfsetispeed(&settings, speed.value()) != 0 || cfsetospeed(&settings, speed.value()) != 0 ||
      tcsetattr(descriptor, TCSANOW, &settings) != 0) {
    return systemError(path, "cannot set raw mode at " + std::to_string(baud) + " baud");
  }
  // What the line held before it was opened is from an unknown time: not stamped as now.
  tcflush(descriptor, TCIFLUSH);
  return port;
}

std::size_t SerialPort::queuedBytes() const {
  int queued = 0;
  if (::ioctl(descriptor_.get(), FIONREAD, &queued) != 0 || queued < 0) return 0;
  return static_cast<std::size_t>(queued);
}

navigation::Result<std::size_t> SerialPort::read(std::span<std::uint8_t> buffer, int timeout_ms) {
  return descriptor_.readWithin(buffer, timeout_ms, path_, "the device hung up");
}

}  // namespace monorail::adapters
