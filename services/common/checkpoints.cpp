#include "checkpoints.hpp"

#include <cstdio>

namespace monorail::service {

void CheckpointKeeper::keep(const nodes::Checkpoint& checkpoint) {
  std::vector<std::uint8_t> bytes = nodes::encodeCheckpoint(checkpoint);
  monorail_Checkpoint sample{};
  std::snprintf(sample.crane_id, sizeof sample.crane_id, "%s", crane_id_.c_str());
  std::snprintf(sample.service, sizeof sample.service, "%s", service_.c_str());
  sample.run_id = checkpoint.run_id;
  sample.sequence_number = checkpoint.sequence;
  sample.t_ns = checkpoint.t_ns;
  sample.data._buffer = bytes.data();
  sample.data._length = static_cast<std::uint32_t>(bytes.size());
  sample.data._maximum = sample.data._length;
  std::string error;
  if (writer_.tryWrite(sample, error) == dds::WriteOutcome::kFailed) status_.error(error);
  if (!file_) return;
  const std::string file_error = file_->lastError();
  if (file_error != file_error_ && !file_error.empty()) status_.error(file_error);
  file_error_ = file_error;
  file_->keep(std::move(bytes));
}

}  // namespace monorail::service
