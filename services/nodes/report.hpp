#pragma once
// What a node tells its host about the samples it handled: counters and the last error. The
// service publishes them on ServiceStatus (service::Status); reprocessing keeps them.
#include <cstdint>
#include <string>

namespace monorail::nodes {

class Report {
 public:
  std::uint64_t samples_in = 0;
  std::uint64_t samples_out = 0;
  std::uint64_t samples_rejected = 0;
  std::uint64_t samples_lost = 0;
  /// Running, but with a part of its inputs excluded (the fusion without its odometer):
  /// ServiceStatus says SERVICE_DEGRADED.
  bool degraded = false;
  /// A bad sample: counted, logged (the first ten and then every hundredth), kept as the
  /// last error.
  void rejected(const std::string& what);
  /// `count` samples that never reached the node: counted, logged (the first ten gaps and then
  /// every hundredth), kept as the last error.
  void lost(std::uint64_t count, const std::string& what);
  /// Something went wrong that is not one sample's fault: logged, kept as the last error.
  void error(const std::string& what);
  const std::string& lastError() const { return last_error_; }

 private:
  std::string last_error_;
  std::uint64_t gaps_ = 0;
};

}  // namespace monorail::nodes
