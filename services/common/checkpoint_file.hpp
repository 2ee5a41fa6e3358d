#pragma once
// A service's last checkpoint in a file, for the service started again on the same host: read
// once at start, replaced after each checkpoint by a thread of its own, so that neither the
// navigation nor Cyclone's receive thread waits for the disk. Each replacement is written to a
// temporary file beside it, flushed to the disk and renamed over it: a crash or a loss of power
// leaves the last whole checkpoint, never a part of one.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../nodes/checkpoint.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::service {

class CheckpointFile {
 public:
  explicit CheckpointFile(std::string path);
  /// Writes the checkpoint still waiting, then stops.
  ~CheckpointFile();
  CheckpointFile(const CheckpointFile&) = delete;
  CheckpointFile& operator=(const CheckpointFile&) = delete;

  const std::string& path() const { return path_; }
  /// The checkpoint in the file; nothing when there is no file; an error naming the file
  /// when it cannot be read or is no checkpoint.
  navigation::Result<std::optional<nodes::Checkpoint>> load() const;
  /// Replaces the file's checkpoint (encodeCheckpoint's bytes) soon; one not yet written when
  /// the next comes is skipped.
  void keep(std::vector<std::uint8_t> bytes);
  /// Why the last write failed; empty when it did not. Any thread.
  std::string lastError() const;

 private:
  void run();
  navigation::Result<navigation::Success> write(const std::vector<std::uint8_t>& bytes) const;

  std::string path_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<std::vector<std::uint8_t>> waiting_;
  std::string last_error_;
  bool stopping_ = false;
  std::thread writer_;  ///< last: it starts once the rest is made
};

}  // namespace monorail::service
