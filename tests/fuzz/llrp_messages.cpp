// Fuzz target: what an LLRP reader sends (adapters/devices/llrp.hpp): the stream cut into
// messages, each decoded as a report, a status and a reader event whatever its type, as a
// reader gone wrong might send them; the reads' times mapped by the reader clock. The first
// byte sets how many bytes each push takes, as TCP splits a stream where it likes. A broken
// stream starts afresh, as the service opens a new connection.
#include <cstddef>
#include <cstdint>
#include <span>

#include "monorail/adapters/devices/llrp.hpp"
#include "monorail/adapters/devices/reader_clock.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monorail::adapters;
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  llrp::MessageStream stream;
  ReaderClock clock;
  std::int64_t arrival_ns = 1'000'000'000;
  for (std::size_t at = 1; at < size; at += chunk) {
    stream.push(std::span(data + at, std::min(chunk, size - at)));
    arrival_ns += 1'000'000;
    for (;;) {
      auto message = stream.next();
      if (!message) {
        stream.reset();
        break;
      }
      if (!message.value()) break;
      const llrp::Message& m = *message.value();
      static_cast<void>(llrp::decodeStatus(m));
      if (const auto event = llrp::decodeReaderEvent(m); event && event.value().utc_us) {
        static_cast<void>(clock.observe(*event.value().utc_us, arrival_ns));
      }
      const auto report = llrp::decodeAccessReport(m);
      if (!report) continue;
      for (const llrp::TagReport& tag : report.value().tags) {
        if (!tag.first_seen_utc_us) continue;
        static_cast<void>(clock.observe(*tag.first_seen_utc_us, arrival_ns));
        static_cast<void>(clock.toHost(*tag.first_seen_utc_us, arrival_ns));
      }
    }
  }
  return 0;
}
