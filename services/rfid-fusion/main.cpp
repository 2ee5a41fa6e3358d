// monorail-rfid-fusion: NavState and RfidRead in; NavCorrection, FusedPose and RailFix out.
// Each NavState of an update is answered at once with its correction; reads are taken at the
// first update at or after their time, whenever they arrive. When the SINS aligns anew (a new
// run), the fusion starts again where its last solution was.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/core/track_fusion.hpp"

namespace monorail {
namespace {

class Fusion {
 public:
  Fusion(const service::ServiceSettings& service, const service::NavigationSettings& navigation,
         double restart_sigma_m, const core::TrackMap& map, dds::Participant& participant)
      : crane_id_(service.crane_id),
        navigation_(navigation),
        restart_sigma_m_(restart_sigma_m),
        fusion_(map, navigation.navigator),
        state_topic_(participant),
        correction_topic_(participant),
        read_topic_(participant),
        pose_topic_(participant),
        fix_topic_(participant),
        states_(participant, state_topic_, crane_id_),
        reads_(participant, read_topic_, crane_id_),
        corrections_(participant, correction_topic_, crane_id_),
        poses_(participant, pose_topic_, crane_id_),
        fixes_(participant, fix_topic_, crane_id_),
        status_(participant, "monorail-rfid-fusion", service.crane_id) {}

  void attach(dds::WaitSet& waitset) {
    waitset.attach(states_.handle());
    waitset.attach(reads_.handle());
  }
  service::Status& status() { return status_; }

  void onWake() {
    states_.updateStatus(status_.wire);
    reads_.updateStatus(status_.wire);
    // Reads first: of what is there, they belong before the updates.
    reads_.takeAll([&](const monorail_RfidRead& read, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(read.crane_id) != crane_id_) return;
      ++status_.samples_in;
      auto converted = dds::fromDds(read);
      if (!converted) return status_.rejected(converted.error().message);
      fusion_.addRead(converted.value());
    });
    states_.takeAll([&](const monorail_NavState& state, const dds_sample_info_t& info) {
      if (info.valid_data && std::string(state.crane_id) == crane_id_) onState(state);
    });
  }

 private:
  void onState(const monorail_NavState& state) {
    ++status_.samples_in;
    if (state.mode == monorail_NAV_ALIGNING) return;
    auto output = dds::fromDds(state);
    if (!output) return status_.rejected(output.error().message);
    if (output.value().alignment) return start(state, *output.value().alignment);
    if (state.run_id != run_id_ || !fusion_.started()) {
      return status_.rejected("NavState crane '" + crane_id_ + "' run " +
                              std::to_string(state.run_id) + " sequence " +
                              std::to_string(state.sequence_number) +
                              ": an update of a run whose alignment was not seen");
    }
    if (state.sequence_number != sequence_ + 1) {
      status_.samples_lost +=
          state.sequence_number > sequence_ + 1 ? state.sequence_number - sequence_ - 1 : 0;
      status_.rejected("NavState crane '" + crane_id_ + "': sequence " +
                       std::to_string(state.sequence_number) + " after " +
                       std::to_string(sequence_));
      if (state.sequence_number <= sequence_) return;
    }
    sequence_ = state.sequence_number;
    send(fusion_.update(*output.value().update));
    publishPose(output.value().update->input_t_ns);
    publishFixes();
  }

  void start(const monorail_NavState& state, const core::AlignmentResult& alignment) {
    const core::TrackNavigatorConfig& config = navigation_.navigator;
    // The first alignment stands where the configuration says; a later one (the SINS started
    // again) where the last solution was, widened by how far the crane may have moved unseen
    // in between: braking to a stand from cruise takes it some metres on.
    const bool again = fusion_.started();
    const double chainage = again ? fusion_.latest().chainage_m : config.init_chainage_m;
    const double sigma = again ? std::max(fusion_.latest().sigma_chainage_m, restart_sigma_m_)
                               : config.init_chainage_sigma_m;
    run_id_ = state.run_id;
    sequence_ = state.sequence_number;
    spdlog::info("run {}: aligned; starting at chainage {:.3f} m, sigma {:.3f} m", run_id_,
                 chainage, sigma);
    send(fusion_.start(alignment, state.sample_period_ns, chainage, sigma));
    publishPose(state.input_t_ns);
  }

  void send(const core::NavigationCorrection& correction) {
    monorail_NavCorrection sample;
    dds::toDds(crane_id_, run_id_, sequence_, correction, sample);
    status_.send(corrections_, sample);
  }

  void publishPose(std::int64_t input_t_ns) {
    monorail_FusedPose pose;
    dds::toDds(crane_id_, fusion_.latest(), input_t_ns, pose);
    status_.send(poses_, pose);
  }

  void publishFixes() {
    for (const core::FixRecord& record : fusion_.takeFixRecords()) {
      monorail_RailFix fix;
      dds::toDds(crane_id_, record, fix);
      spdlog::info("tag {}: innovation {:+.3f} m, NIS {:.2f}, {}", record.fix.epc,
                   record.record.innovation(0), record.record.normalised_innovation_squared,
                   record.record.accepted ? "accepted" : "rejected");
      status_.send(fixes_, fix);
    }
    for (const core::RfidEvent& event : fusion_.takeRfidEvents()) {
      monorail_RailFix fix;
      dds::toDds(crane_id_, event, fix);
      spdlog::warn("tag {}: {}", event.epc,
                   event.kind == core::RfidEvent::Kind::kMissedTag ? "missed" : "unknown");
      status_.send(fixes_, fix);
    }
  }

  std::string crane_id_;
  service::NavigationSettings navigation_;
  double restart_sigma_m_;
  core::TrackFusion fusion_;
  dds::Topic<monorail_NavState> state_topic_;
  dds::Topic<monorail_NavCorrection> correction_topic_;
  dds::Topic<monorail_RfidRead> read_topic_;
  dds::Topic<monorail_FusedPose> pose_topic_;
  dds::Topic<monorail_RailFix> fix_topic_;
  dds::Reader<monorail_NavState> states_;
  dds::Reader<monorail_RfidRead> reads_;
  dds::Writer<monorail_NavCorrection> corrections_;
  dds::Writer<monorail_FusedPose> poses_;
  dds::Writer<monorail_RailFix> fixes_;
  service::Status status_;
  std::uint64_t run_id_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-rfid-fusion", "the track-constrained fusion of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto navigation = service::readNavigationSettings(startup.config());
  if (!navigation) return startup.fail(navigation.error().message);
  service::Section section = startup.config().section("fusion");
  const double restart_sigma_m = section.number("restart_chainage_sigma_m", 10.0, 0.01, 1000.0);
  if (auto done = section.finish(); !done) return startup.fail(done.error().message);
  auto map = service::loadMap(navigation.value());
  if (!map) return startup.fail(map.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    Fusion fusion(startup.settings(), navigation.value(), restart_sigma_m, map.value(),
                  participant);
    dds::WaitSet waitset(participant);
    fusion.attach(waitset);
    startup.signals().notify(waitset);
    service::runLoop(waitset, fusion.status(), [&](const auto&) { fusion.onWake(); });
  });
}
