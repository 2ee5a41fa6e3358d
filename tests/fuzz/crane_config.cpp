// Fuzz target: a crane's configuration (crane.toml), read as every service and `monorail
// reprocess` read it: the parse, then each section's reader. Bad input is an error naming the
// file's line or the section's key, never a crash.
#include <cstddef>
#include <cstdint>

#include "../../services/common/node_settings.hpp"
#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace service = monorail::service;
  auto config = service::Config::load(monorail::fuzz::inputFile("crane.toml", data, size));
  if (!config) return 0;
  static_cast<void>(service::readServiceSettings(config.value()));
  static_cast<void>(service::readSecuritySettings(config.value()));
  static_cast<void>(service::readSinsSettings(config.value(), "crane-1"));
  static_cast<void>(service::readFusionSettings(config.value(), "crane-1"));
  static_cast<void>(service::readAdvisorSettings(config.value(), "crane-1"));
  return 0;
}
