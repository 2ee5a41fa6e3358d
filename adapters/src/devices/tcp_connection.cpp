#include "monorail/adapters/devices/tcp_connection.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <utility>

namespace monorail::adapters {
namespace {

navigation::Error systemError(const std::string& peer, const std::string& what, int error) {
  return navigation::Error{peer + ": " + what + ": " + std::strerror(error)};
}

/// One address tried: non-blocking connect, waited for with poll.
navigation::Result<int> connectTo(const addrinfo& address, const std::string& peer,
                                  int timeout_ms) {
  const int descriptor =
      ::socket(address.ai_family, address.ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (descriptor < 0) return systemError(peer, "cannot make a socket", errno);
  if (::connect(descriptor, address.ai_addr, address.ai_addrlen) != 0 && errno != EINPROGRESS) {
    const int error = errno;
    ::close(descriptor);
    return systemError(peer, "cannot connect", error);
  }
  pollfd waiting{descriptor, POLLOUT, 0};
  if (::poll(&waiting, 1, timeout_ms) <= 0) {
    ::close(descriptor);
    return navigation::Error{peer + ": no answer within " + std::to_string(timeout_ms) + " ms"};
  }
  int error = 0;
  socklen_t size = sizeof error;
  ::getsockopt(descriptor, SOL_SOCKET, SO_ERROR, &error, &size);
  if (error != 0) {
    ::close(descriptor);
    return systemError(peer, "cannot connect", error);
  }
  // Reports are small and the reader's time matters: no Nagle delay on what is sent back.
  const int on = 1;
  ::setsockopt(descriptor, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  return descriptor;
}

}  // namespace

navigation::Result<std::pair<std::string, std::uint16_t>> hostAndPort(const std::string& text,
                                                                      std::uint16_t default_port) {
  std::string host = text;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos) return navigation::Error{"'" + text + "': no closing ]"};
    host = text.substr(1, close - 1);
    if (close + 1 < text.size()) {
      if (text[close + 1] != ':')
        return navigation::Error{"'" + text + "': expected :port after ]"};
      port = text.substr(close + 2);
    }
  } else if (const auto colon = text.find(':');
             colon != std::string::npos && text.find(':', colon + 1) == std::string::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (host.empty()) return navigation::Error{"'" + text + "': no host"};
  if (port.empty()) return std::pair{host, default_port};
  char* end = nullptr;
  const long number = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || number < 1 || number > 65535) {
    return navigation::Error{"'" + text + "': port '" + port + "' is not 1 to 65535"};
  }
  return std::pair{host, static_cast<std::uint16_t>(number)};
}

navigation::Result<TcpConnection> TcpConnection::connect(const std::string& host,
                                                         std::uint16_t port, int timeout_ms) {
  const std::string peer = host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int failed = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
      failed != 0) {
    return navigation::Error{peer + ": cannot resolve: " + ::gai_strerror(failed)};
  }
  const std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)> addresses(found, ::freeaddrinfo);
  navigation::Error last{peer + ": no address"};
  for (const addrinfo* address = found; address != nullptr; address = address->ai_next) {
    auto descriptor = connectTo(*address, peer, timeout_ms);
    if (descriptor) return TcpConnection(peer, descriptor.value());
    last = descriptor.error();
  }
  return last;
}

navigation::Result<std::size_t> TcpConnection::read(std::span<std::uint8_t> buffer,
                                                    int timeout_ms) {
  return descriptor_.readWithin(buffer, timeout_ms, peer_, "the reader closed the connection");
}

navigation::Result<navigation::Success> TcpConnection::write(std::span<const std::uint8_t> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t count =
        ::send(descriptor_.get(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (count > 0) {
      sent += static_cast<std::size_t>(count);
      continue;
    }
    if (count < 0 && errno == EINTR) continue;
    if (count < 0 && errno == EAGAIN) {
      // The socket is non-blocking: wait, briefly, for the reader to take what was sent.
      pollfd waiting{descriptor_.get(), POLLOUT, 0};
      if (::poll(&waiting, 1, 1000) > 0) continue;
      return navigation::Error{peer_ + ": the reader takes nothing for 1 s"};
    }
    return systemError(peer_, "cannot send", errno);
  }
  return navigation::Success{};
}

}  // namespace monorail::adapters
