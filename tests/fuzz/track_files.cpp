// Fuzz target: the surveyed track and its tags (track.csv, tags.csv), as every navigation
// service loads them. The input is both files, split at its first NUL byte.
#include "monorail/adapters/track_files.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* split = std::find(data, data + size, std::uint8_t{0});
  const std::size_t track_size = static_cast<std::size_t>(split - data);
  const std::string track = monorail::fuzz::inputFile("track.csv", data, track_size);
  const std::size_t rest = track_size < size ? size - track_size - 1 : 0;
  const std::string tags = monorail::fuzz::inputFile("tags.csv", split + (rest > 0 ? 1 : 0), rest);
  static_cast<void>(monorail::adapters::loadTrackMap(track, tags));
  return 0;
}
