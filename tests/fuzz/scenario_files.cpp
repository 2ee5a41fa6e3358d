// Fuzz target: the simulator's scenario files (TOML), as monorail-sim and `monorail simulate`
// load them. Bad input is an error naming the file, line and key, never a crash.
#include <cstddef>
#include <cstdint>

#include "input_file.hpp"
#include "monorail/adapters/simulation/scenario_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static_cast<void>(
      monorail::adapters::loadScenario(monorail::fuzz::inputFile("scenario.toml", data, size)));
  return 0;
}
