// monorail-sins: ImuBatch in, NavState out. Aligns while the crane stands, then runs the
// compensated strapdown (nodes::SinsNode); after each update it waits for the fusion's
// NavCorrection of that update (when a fusion is there) and takes it before the next, so the
// distributed navigation computes what the offline one does.
#include <chrono>
#include <mutex>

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
        imu_topic_(participant),
        state_topic_(participant),
        correction_topic_(participant),
        imu_(participant, imu_topic_, settings_.node.crane_id),
        states_(participant, state_topic_, settings_.node.crane_id),
        corrections_(participant, correction_topic_, settings_.node.crane_id),
        correction_wait_(participant),
        status_(participant, "monorail-sins", settings.node.crane_id),
        node_(
            settings.node, map, status_,
            [this](const monorail_NavState& state) { status_.send(states_, state); },
            [this](std::uint64_t sequence) { answer(sequence); }) {
    correction_wait_.attach(corrections_.handle());
  }

  dds_entity_t imuReader() const { return imu_.handle(); }
  service::Status& status() { return status_; }

  void onWake() {
    imu_.updateStatus(status_.wire);
    imu_.takeAll([&](const monorail_ImuBatch& batch, const dds_sample_info_t& info) {
      if (info.valid_data) node_.onBatch(batch);
    });
  }

 private:
  /// Waits for the correction of update `sequence` while a fusion is matched and alive; after
  /// one that did not come in time, goes on uncorrected until the fusion answers again (a new
  /// run waits again). A correction that comes late is taken as a change of the state now.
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
      if (answered || !fusion_answers_ || !fusion_there) return;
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
  dds::Topic<monorail_ImuBatch> imu_topic_;
  dds::Topic<monorail_NavState> state_topic_;
  dds::Topic<monorail_NavCorrection> correction_topic_;
  dds::Reader<monorail_ImuBatch> imu_;
  dds::Writer<monorail_NavState> states_;
  dds::Reader<monorail_NavCorrection> corrections_;
  dds::WaitSet correction_wait_;
  service::Status status_;
  nodes::SinsNode node_;
  dds::StatusCounts correction_status_;  ///< of the corrections reader: is a fusion there
  std::uint64_t answering_run_ = 0;
  bool fusion_answers_ = true;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-sins", "the compensated strapdown of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto settings = service::readSinsSettings(startup.config(), startup.settings().crane_id);
  if (!settings) return startup.fail(settings.error().message);
  auto navigation = service::readNavigationSettings(startup.config());
  if (!navigation) return startup.fail(navigation.error().message);
  auto map = service::loadMap(navigation.value());
  if (!map) return startup.fail(map.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    Sins sins(settings.value(), map.value(), participant);
    dds::WaitSet waitset(participant);
    waitset.attach(sins.imuReader());
    startup.signals().notify(waitset);
    std::mutex unshared;  // the SINS has no listener: it waits for each correction itself
    service::runLoop(waitset, sins.status(), unshared, [&](const auto&) { sins.onWake(); });
  });
}
