#pragma once
// Where the SINS's and the fusion's checkpoints go, and where they come back from: each one
// the node takes is written on the Checkpoint topic (for a capture, and `monorail reprocess`
// of it) and, when the configuration names one, into the service's checkpoint file, whose
// checkpoint the node takes up at start.
#include <spdlog/spdlog.h>

#include <optional>
#include <string>

#include "../nodes/checkpoint.hpp"
#include "checkpoint_file.hpp"
#include "monorail/adapters/dds/endpoints.hpp"
#include "service.hpp"

namespace monorail::service {

class CheckpointKeeper {
 public:
  /// Never waits to write (the fusion writes from Cyclone's receive thread): a checkpoint that
  /// finds no room is skipped, the next comes within a second of sensor time.
  CheckpointKeeper(dds::Participant& participant, const std::string& crane_id,
                   const std::string& service, const std::string& file, Status& status)
      : crane_id_(crane_id),
        service_(service),
        writer_(participant, crane_id, dds::WriteWait::kNever),
        status_(status) {
    if (!file.empty()) file_.emplace(file);
  }

  /// Takes up the file's checkpoint into `node`, saying whether and why (not), then keeps
  /// every checkpoint the node takes.
  template <typename Node>
  void serve(Node& node) {
    if (file_) takeUp(node);
    node.onCheckpoint([this](const nodes::Checkpoint& c) { keep(c); });
  }

 private:
  template <typename Node>
  void takeUp(Node& node) {
    auto loaded = file_->load();
    if (!loaded) return status_.error("checkpoint not taken up: " + loaded.error().message);
    if (!loaded.value()) {
      return spdlog::info("no checkpoint in {} yet: starting afresh", file_->path());
    }
    const nodes::Checkpoint& checkpoint = *loaded.value();
    if (auto restored = node.restore(checkpoint); !restored) {
      return status_.error(file_->path() + ": checkpoint not taken up: " +
                           restored.error().message + "; starting afresh");
    }
    spdlog::info("took up the checkpoint in {}: run {}, after update {} at {:.3f} s of sensor time",
                 file_->path(), checkpoint.run_id, checkpoint.sequence,
                 static_cast<double>(checkpoint.t_ns) * 1e-9);
  }
  void keep(const nodes::Checkpoint& checkpoint);

  std::string crane_id_;
  std::string service_;
  dds::Writer<monorail_Checkpoint> writer_;
  Status& status_;
  std::optional<CheckpointFile> file_;
  std::string file_error_;  ///< the last said
};

}  // namespace monorail::service
