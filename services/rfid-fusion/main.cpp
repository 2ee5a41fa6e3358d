// monorail-rfid-fusion: NavState, RfidRead and DriveState in; NavCorrection, FusedPose and RailFix
// out (nodes::FusionNode). Each NavState of an update is answered at once with its correction;
// reads are taken at the first update at or after their time, whenever they arrive. When the
// SINS aligns anew (a new run), the fusion starts again where its last solution was.
// NavStates are handled in Cyclone's receive thread as they arrive (dds::DataListener): the
// chain's latency is one thread wake-up shorter. What that thread writes never waits there
// (service::Outbox).
#include <mutex>
#include <optional>

#include "../common/checkpoints.hpp"
#include "../common/node_settings.hpp"
#include "../common/outbox.hpp"
#include "../common/startup.hpp"

namespace monorail {
namespace {

/// The FusionNode on DDS.
class Fusion {
 public:
  Fusion(const service::FusionSettings& settings, const navigation::TrackMap& map,
         dds::Participant& participant)
      : crane_id_(settings.node.crane_id),
        states_(participant, crane_id_),
        reads_(participant, crane_id_),
        drive_(participant, crane_id_),
        corrections_(participant, crane_id_, dds::WriteWait::kNever),
        poses_(participant, crane_id_, dds::WriteWait::kNever),
        fixes_(participant, crane_id_, dds::WriteWait::kNever),
        status_(participant, "monorail-rfid-fusion", settings.node.crane_id),
        correction_box_(corrections_, status_, [this] { wakeService(); }),
        pose_box_(poses_, status_, [this] { wakeService(); }),
        fix_box_(fixes_, status_, [this] { wakeService(); }),
        node_(settings.node, map, status_,
              {[this](const monorail_NavCorrection& c) { correction_box_.send(c); },
               [this](const monorail_FusedPose& p) { pose_box_.send(p); },
               [this](const monorail_RailFix& f) { fix_box_.send(f); }}),
        checkpoints_(participant, crane_id_, "monorail-rfid-fusion", settings.checkpoint_file,
                     status_) {
    checkpoints_.serve(node_);
    service::listenGuarded(state_listener_, states_.handle(), guard_, status_, "NavStates",
                           [this] { onWake(); });
  }

  /// Reads, the drive and the readers' statuses wake the service's own thread.
  void attach(dds::WaitSet& waitset) {
    waitset.attach(states_.handle());
    waitset.attach(reads_.handle());
    waitset.attach(drive_.handle());
    const std::lock_guard lock(guard_);
    waitset_ = &waitset;
  }
  /// The service's thread, not holding guard(): writes what waited for the readers.
  void drainOutboxes() {
    correction_box_.drain(guard_, kAckWait);
    pose_box_.drain(guard_, kAckWait);
    fix_box_.drain(guard_, kAckWait);
  }
  service::Status& status() { return status_; }
  std::mutex& guard() { return guard_; }

  /// Holding guard().
  void onWake() {
    states_.updateStatus(status_.wire);
    reads_.updateStatus(status_.wire);
    drive_.updateStatus(status_.wire);
    // Reads and the drive first: of what is there, they belong before the updates.
    reads_.takeAll([&](const monorail_RfidRead& read, const dds_sample_info_t& info) {
      if (info.valid_data) node_.onRead(read);
    });
    drive_.takeAll([&](const monorail_DriveState& drive, const dds_sample_info_t& info) {
      if (info.valid_data) node_.onDrive(drive);
    });
    states_.takeAll([&](const monorail_NavState& state, const dds_sample_info_t& info) {
      if (info.valid_data) node_.onState(state);
    });
  }

 private:
  static constexpr dds_duration_t kAckWait = DDS_MSECS(100);
  /// Holding guard().
  void wakeService() {
    if (waitset_ != nullptr) waitset_->wake();
  }

  std::string crane_id_;
  dds::Reader<monorail_NavState> states_;
  dds::Reader<monorail_RfidRead> reads_;
  dds::Reader<monorail_DriveState> drive_;
  dds::Writer<monorail_NavCorrection> corrections_;
  dds::Writer<monorail_FusedPose> poses_;
  dds::Writer<monorail_RailFix> fixes_;
  service::Status status_;
  service::Outbox<dds::Writer<monorail_NavCorrection>> correction_box_;
  service::Outbox<dds::Writer<monorail_FusedPose>> pose_box_;
  service::Outbox<dds::Writer<monorail_RailFix>> fix_box_;
  nodes::FusionNode node_;
  service::CheckpointKeeper checkpoints_;
  std::mutex guard_;  ///< the node and the status, between the listener and the service's thread
  dds::WaitSet* waitset_ = nullptr;
  /// Last: it goes first, before what its callback uses.
  std::optional<dds::DataListener> state_listener_;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-rfid-fusion", "the track-constrained fusion of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  return service::runNavigationService<Fusion>(startup, service::readFusionSettings);
}
