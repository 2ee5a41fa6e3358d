#include "report.hpp"

#include <spdlog/spdlog.h>

namespace monorail::nodes {

void Report::rejected(const std::string& what) {
  ++samples_rejected;
  if (samples_rejected <= 10 || samples_rejected % 100 == 0) {
    spdlog::warn("rejected ({} so far): {}", samples_rejected, what);
  }
  last_error_ = what;
}

void Report::lost(std::uint64_t count, const std::string& what) {
  samples_lost += count;
  if (++gaps_ <= 10 || gaps_ % 100 == 0) {
    spdlog::warn("lost {} ({} so far, in {} gaps): {}", count, samples_lost, gaps_, what);
  }
  last_error_ = what;
}

void Report::error(const std::string& what) {
  spdlog::error("{}", what);
  last_error_ = what;
}

}  // namespace monorail::nodes
