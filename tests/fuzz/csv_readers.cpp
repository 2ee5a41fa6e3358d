// Fuzz target: the CSV readers of `monorail fuse` and monorail-imu (IMU, RFID reads, crane
// control's drive). The first byte picks the reader; the rest is the file, read to its end or
// its first error. A reader must never crash, hang or read out of bounds: bad input is an
// error naming file and line.
#include <cstddef>
#include <cstdint>

#include "input_file.hpp"
#include "monorail/adapters/drive_csv.hpp"
#include "monorail/adapters/imu_csv.hpp"
#include "monorail/adapters/rfid_csv.hpp"

namespace {

template <typename Reader>
void readAll(const std::string& path) {
  auto reader = Reader::open(path);
  if (!reader) return;
  for (;;) {
    auto next = reader.value().next();
    if (!next || !next.value()) return;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = monorail::fuzz::inputFile("input.csv", data + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      readAll<monorail::adapters::ImuCsvReader>(path);
      break;
    case 1:
      readAll<monorail::adapters::RfidCsvReader>(path);
      break;
    default:
      readAll<monorail::adapters::DriveCsvReader>(path);
      break;
  }
  return 0;
}
