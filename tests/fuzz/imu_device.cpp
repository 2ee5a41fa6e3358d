// Fuzz target: the serial IMU's decoding, from the bytes of the line to stamped body-frame
// samples (adapters/devices: the KVH 1750 decoder, the device clock, the mounting). The input
// is a sequence of reads: a byte for the read's length, one for the milliseconds since the
// last read (255: the device reopened), then that many bytes. The first byte picks the output
// mode. Besides crashing, hanging or reading out of bounds, it must never stamp a sample at
// or before the last one of its stream.
#include "monorail/adapters/devices/imu_device.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monorail::adapters;
  if (size == 0) return 0;
  ImuDeviceSettings settings;
  settings.output = data[0] % 2 == 0 ? ImuOutput::kIncrements : ImuOutput::kRates;
  settings.clock.nominal_rate_hz = 1000.0;
  auto device = ImuDevice::create(settings);
  if (!device) std::abort();
  std::int64_t arrival_ns = 1'000'000'000;
  std::int64_t last_stamp_ns = 0;
  std::size_t at = 1;
  while (at + 2 <= size) {
    const std::size_t length = data[at];
    const std::uint8_t pause_ms = data[at + 1];
    at += 2;
    const std::size_t count = std::min(length, size - at);
    if (pause_ms == 255) device.value().reopened();
    arrival_ns += std::int64_t{pause_ms} * 1'000'000;
    const DeviceRead read = device.value().take(std::span(data + at, count), arrival_ns);
    for (const DeviceSample& sample : read.samples) {
      if (!sample.new_stream && sample.sample.t_ns <= last_stamp_ns) std::abort();
      last_stamp_ns = sample.sample.t_ns;
    }
    at += count;
  }
  return 0;
}
