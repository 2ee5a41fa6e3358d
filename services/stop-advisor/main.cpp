// monorail-stop-advisor: FusedPose and StopTarget in, StopAdvisory out (nodes::AdvisorNode).
// Every pose goes through the advisor; its advice is published at advisor.rate_hz of sensor
// time and at once when the phase or the claim changes. When poses stop coming (the fusion or
// the SINS died or stalled) it advises standing still, every 100 ms, until they return.
// Poses are handled in Cyclone's receive thread as they arrive (dds::DataListener): the
// chain's latency is one thread wake-up shorter. What that thread writes never waits there
// (service::Outbox).
#include <chrono>
#include <mutex>
#include <optional>

#include "../common/node_settings.hpp"
#include "../common/outbox.hpp"
#include "../common/startup.hpp"

namespace monorail {
namespace {

/// The AdvisorNode on DDS, with the wall-clock watch of the poses.
class Advisor {
 public:
  Advisor(const service::AdvisorSettings& settings, const navigation::TrackMap& map,
          dds::Participant& participant)
      : crane_id_(settings.node.crane_id),
        pose_timeout_(settings.pose_timeout_s),
        poses_(participant, crane_id_),
        targets_(participant, crane_id_),
        advisories_(participant, crane_id_, dds::WriteWait::kNever),
        status_(participant, "monorail-stop-advisor", settings.node.crane_id),
        advisory_box_(advisories_, status_,
                      [this] {
                        if (waitset_ != nullptr) waitset_->wake();
                      }),
        node_(settings.node, map, status_,
              [this](const monorail_StopAdvisory& a) { advisory_box_.send(a); }) {
    service::listenGuarded(pose_listener_, poses_.handle(), guard_, status_, "FusedPoses",
                           [this] { onWake(); });
  }

  /// Targets, the readers' statuses and the watch of the poses wake the service's own thread.
  void attach(dds::WaitSet& waitset) {
    waitset.attach(poses_.handle());
    waitset.attach(targets_.handle());
    const std::lock_guard lock(guard_);
    waitset_ = &waitset;
  }
  /// The service's thread, not holding guard(): writes what waited for the readers.
  void drainOutboxes() { advisory_box_.drain(guard_, kAckWait); }
  service::Status& status() { return status_; }
  std::mutex& guard() { return guard_; }

  /// Holding guard().
  void onWake() {
    poses_.updateStatus(status_.wire);
    targets_.updateStatus(status_.wire);
    targets_.takeAll([&](const monorail_StopTarget& target, const dds_sample_info_t& info) {
      node_.onTarget(target, info.valid_data, info.instance_state == DDS_IST_ALIVE);
    });
    poses_.takeAll([&](const monorail_FusedPose& pose, const dds_sample_info_t& info) {
      if (!info.valid_data || !node_.onPose(pose)) return;
      last_pose_ = std::chrono::steady_clock::now();
      if (waiting_) spdlog::info("poses are back");
      waiting_ = false;
    });
    const auto now = std::chrono::steady_clock::now();
    if (now - last_pose_ > pose_timeout_ && now - last_safe_ >= std::chrono::milliseconds(100)) {
      last_safe_ = now;
      if (!waiting_)
        spdlog::warn("no FusedPose for {} s: advising to stand", pose_timeout_.count());
      waiting_ = true;
      node_.onPoseTimeout();
    }
  }

 private:
  static constexpr dds_duration_t kAckWait = DDS_MSECS(100);
  std::string crane_id_;
  std::chrono::duration<double> pose_timeout_;
  dds::Reader<monorail_FusedPose> poses_;
  dds::Reader<monorail_StopTarget> targets_;
  dds::Writer<monorail_StopAdvisory> advisories_;
  service::Status status_;
  service::Outbox<dds::Writer<monorail_StopAdvisory>> advisory_box_;
  nodes::AdvisorNode node_;
  std::chrono::steady_clock::time_point last_pose_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_safe_{};
  bool waiting_ = false;  ///< advising to stand for want of poses
  std::mutex guard_;  ///< the node and the status, between the listener and the service's thread
  dds::WaitSet* waitset_ = nullptr;
  /// Last: it goes first, before what its callback uses.
  std::optional<dds::DataListener> pose_listener_;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-stop-advisor", "the parking-stop advisory of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  return service::runNavigationService<Advisor>(startup, service::readAdvisorSettings);
}
