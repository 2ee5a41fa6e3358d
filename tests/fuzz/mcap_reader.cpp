// Fuzz target: the MCAP reader behind monorail reprocess, report and replay. A damaged capture
// is read as far as it is intact, each problem with its offset; never a crash.
#include <cstddef>
#include <cstdint>

#include "input_file.hpp"
#include "monorail/adapters/mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = monorail::fuzz::inputFile("capture.mcap", data, size);
  static_cast<void>(monorail::mcap::readAll(path));
  return 0;
}
