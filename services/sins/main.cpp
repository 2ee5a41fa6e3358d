// monorail-sins: ImuBatch in, NavState out. Aligns while the crane stands, then runs the
// compensated strapdown (nodes::SinsNode); after each update it waits for the fusion's
// NavCorrection of that update (when a fusion is there) and takes it before the next, so the
// distributed navigation computes what the offline one does.
#include <chrono>
#include <mutex>

#include "../common/checkpoints.hpp"
#include "../common/node_settings.hpp"
#include "../common/startup.hpp"

namespace monorail {
namespace {

/// The SinsNode on DDS: batches from the reader, states to the writer, and after each update
/// a wait for the fusion's correction of it.
class Sins {
 public:
  Sins(const service::SinsSettings& settings, const navigation::TrackMap& map,
       dds::Participant& participant)
      : settings_(settings),
        imu_(participant, settings_.node.crane_id),
        states_(participant, settings_.node.crane_id),
        corrections_(participant, settings_.node.crane_id),
        correction_wait_(participant),
        status_(participant, "monorail-sins", settings.node.crane_id),
        node_(
            settings.node, map, status_,
            [this](const monorail_NavState& state) { status_.send(states_, state); },
            [this](std::uint64_t sequence) { answer(sequence); }),
        checkpoints_(participant, settings.node.crane_id, "monorail-sins", settings.checkpoint_file,
                     status_) {
    correction_wait_.attach(corrections_.handle());
    checkpoints_.serve(node_);
    // Restarted mid-run, it waits for the fusion that corrected the run, restarting beside it,
    // before the updates it computes again: uncorrected, they would not be the ones it answered.
    fusion_seen_ = node_.fusionCorrected();
  }

  /// Batches and their reader's statuses wake the service's thread.
  void attach(dds::WaitSet& waitset) { waitset.attach(imu_.handle()); }
  service::Status& status() { return status_; }
  /// Unshared: the SINS has no listener, it waits for each correction itself.
  std::mutex& guard() { return guard_; }

  void onWake() {
    imu_.updateStatus(status_.wire);
    imu_.takeAll([&](const monorail_ImuBatch& batch, const dds_sample_info_t& info) {
      if (info.valid_data) node_.onBatch(batch);
    });
  }

 private:
  /// Waits for the correction of update `sequence` while a fusion is matched and alive, or,
  /// once one was, for it to come back (restarted, it takes up its checkpoint and answers);
  /// after one that did not come in time, goes on uncorrected until the fusion answers again
  /// (a new run waits again). A correction that comes late is taken as a change of the state
  /// now.
  void answer(std::uint64_t sequence) {
    if (node_.runId() != answering_run_) {
      answering_run_ = node_.runId();
      fusion_answers_ = true;
    }
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(settings_.correction_timeout_s);
    for (;;) {
      corrections_.updateStatus(correction_status_);
      bool answered = false;
      corrections_.takeAll([&](const monorail_NavCorrection& c, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        const auto taken = node_.takeCorrection(c, sequence);
        if (taken == nodes::SinsNode::Taken::kIgnored) return;
        fusion_answers_ = true;
        answered = answered || taken == nodes::SinsNode::Taken::kAnswered;
      });
      const bool fusion_there =
          correction_status_.matched_endpoints > 0 && correction_status_.alive_writers > 0;
      fusion_seen_ = fusion_seen_ || fusion_there;
      if (answered || !fusion_answers_ || !fusion_seen_) return;
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) {
        status_.error("no NavCorrection for update " + std::to_string(sequence) + " within " +
                      std::to_string(settings_.correction_timeout_s) +
                      " s: going on uncorrected until the fusion answers");
        fusion_answers_ = false;
        return;
      }
      correction_wait_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    }
  }

  service::SinsSettings settings_;
  dds::Reader<monorail_ImuBatch> imu_;
  dds::Writer<monorail_NavState> states_;
  dds::Reader<monorail_NavCorrection> corrections_;
  dds::WaitSet correction_wait_;
  service::Status status_;
  nodes::SinsNode node_;
  dds::StatusCounts correction_status_;  ///< of the corrections reader: is a fusion there
  std::uint64_t answering_run_ = 0;
  bool fusion_answers_ = true;
  bool fusion_seen_ = false;  ///< a fusion was there: one gone is waited for, as restarting
  service::CheckpointKeeper checkpoints_;
  std::mutex guard_;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-sins", "the compensated strapdown of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  return service::runNavigationService<Sins>(startup, service::readSinsSettings);
}
