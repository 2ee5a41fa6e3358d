#pragma once
// A client's TCP connection for a device on the network (an RFID reader): connecting with a
// time-out, reads that wait with a time-out, whole writes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "monorail/adapters/devices/file_descriptor.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::adapters {

/// "host", "host:port", "[v6]:port": the host and the port (`default_port` when none).
navigation::Result<std::pair<std::string, std::uint16_t>> hostAndPort(const std::string& text,
                                                                      std::uint16_t default_port);

class TcpConnection {
 public:
  /// Connects to `host` (a name or an address) at `port` within `timeout_ms`; an error names
  /// the address and the reason.
  static navigation::Result<TcpConnection> connect(const std::string& host, std::uint16_t port,
                                                   int timeout_ms);

  /// What has come, waiting up to `timeout_ms` for the first byte: 0 bytes on a time-out, an
  /// error when the peer closed or the connection broke.
  navigation::Result<std::size_t> read(std::span<std::uint8_t> buffer, int timeout_ms);
  navigation::Result<navigation::Success> write(std::span<const std::uint8_t> bytes);
  const std::string& peer() const { return peer_; }

 private:
  TcpConnection(std::string peer, int descriptor)
      : peer_(std::move(peer)), descriptor_(descriptor) {}
  std::string peer_;
  FileDescriptor descriptor_;
};

}  // namespace monorail::adapters
