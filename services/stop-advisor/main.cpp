// monorail-stop-advisor: FusedPose and StopTarget in, StopAdvisory out. Every pose goes
// through the advisor; its advice is published at advisor.rate_hz of sensor time and at once
// when the phase or the claim changes. When poses stop coming (the fusion or the SINS died or
// stalled) it advises standing still, every 100 ms, until they return.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/core/stop_advisor.hpp"

namespace monorail {
namespace {

struct AdvisorSettings {
  core::StopAdvisorConfig advisor;
  double pose_timeout_s = 0.5;
  double rate_hz = 50.0;
};

class Advisor {
 public:
  Advisor(const service::ServiceSettings& service, const core::TrackMap& map,
          const AdvisorSettings& settings, dds::Participant& participant)
      : crane_id_(service.crane_id),
        advisor_(map, settings.advisor),
        pose_timeout_(settings.pose_timeout_s),
        period_ns_(static_cast<std::int64_t>(1e9 / settings.rate_hz)),
        pose_topic_(participant),
        target_topic_(participant),
        advisory_topic_(participant),
        poses_(participant, pose_topic_, crane_id_),
        targets_(participant, target_topic_, crane_id_),
        advisories_(participant, advisory_topic_, crane_id_),
        status_(participant, "monorail-stop-advisor", service.crane_id) {}

  void attach(dds::WaitSet& waitset) {
    waitset.attach(poses_.handle());
    waitset.attach(targets_.handle());
  }
  service::Status& status() { return status_; }

  void onWake() {
    poses_.updateStatus(status_.wire);
    targets_.updateStatus(status_.wire);
    targets_.takeAll([&](const monorail_StopTarget& target, const dds_sample_info_t& info) {
      if (std::string(target.crane_id) != crane_id_) return;
      ++status_.samples_in;
      if (!info.valid_data) {
        if (info.instance_state != DDS_IST_ALIVE && std::string(target.target_id) == target_id_) {
          spdlog::info("target '{}' cancelled", target_id_);
          advisor_.cancelTarget();
          target_id_.clear();
        }
        return;
      }
      auto converted = dds::fromDds(target);
      if (!converted) return status_.rejected(converted.error().message);
      spdlog::info("target '{}' at {:.3f} m, tolerance {:.3f} m", converted.value().id,
                   converted.value().chainage_m, converted.value().tolerance_m);
      target_id_ = converted.value().id;
      advisor_.setTarget(converted.value());
    });
    poses_.takeAll([&](const monorail_FusedPose& pose, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(pose.crane_id) != crane_id_) return;
      ++status_.samples_in;
      auto state = dds::fromDds(pose);
      if (!state) return status_.rejected(state.error().message);
      last_pose_ = std::chrono::steady_clock::now();
      last_pose_ns_ = state.value().t_ns;
      if (state.value().status == core::NavigationStatus::kAligning) return;
      last_input_ns_ = pose.input_t_ns;
      const core::StopAdvisory advisory = advisor_.advise(state.value());
      if (advisory.phase != last_phase_ || advisory.in_tolerance != last_claim_ ||
          advisory.t_ns - last_published_ns_ >= period_ns_ || without_pose_) {
        publish(advisory);
      }
    });
    const auto now = std::chrono::steady_clock::now();
    if (now - last_pose_ > pose_timeout_ && now - last_safe_ >= std::chrono::milliseconds(100)) {
      last_safe_ = now;
      if (!without_pose_)
        spdlog::warn("no FusedPose for {} s: advising to stand", pose_timeout_.count());
      without_pose_ = true;
      publish(advisor_.withoutPose(last_pose_ns_));
      return;
    }
  }

 private:
  void publish(const core::StopAdvisory& advisory) {
    if (advisory.phase != core::StopPhase::kNoPose && without_pose_) {
      spdlog::info("poses are back");
      without_pose_ = false;
    }
    if (advisory.phase != last_phase_) {
      spdlog::info("{}: {:.3f} m to go, advised {:.2f} m/s, confidence {:.3f}",
                   core::toString(advisory.phase), advisory.distance_to_go_m,
                   advisory.advised_speed_mps, advisory.confidence);
      last_phase_ = advisory.phase;
    }
    last_claim_ = advisory.in_tolerance;
    last_published_ns_ = advisory.t_ns;
    monorail_StopAdvisory sample;
    dds::toDds(crane_id_, advisory, last_input_ns_, sample);
    status_.send(advisories_, sample);
  }

  std::string crane_id_;
  core::StopAdvisor advisor_;
  std::chrono::duration<double> pose_timeout_;
  std::int64_t period_ns_;
  dds::Topic<monorail_FusedPose> pose_topic_;
  dds::Topic<monorail_StopTarget> target_topic_;
  dds::Topic<monorail_StopAdvisory> advisory_topic_;
  dds::Reader<monorail_FusedPose> poses_;
  dds::Reader<monorail_StopTarget> targets_;
  dds::Writer<monorail_StopAdvisory> advisories_;
  service::Status status_;
  std::string target_id_;
  std::chrono::steady_clock::time_point last_pose_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_safe_{};
  std::int64_t last_pose_ns_ = 0;
  std::int64_t last_input_ns_ = 0;  ///< of the last pose: the advisory reflects it
  bool without_pose_ = false;
  core::StopPhase last_phase_ = core::StopPhase::kIdle;
  bool last_claim_ = false;
  std::int64_t last_published_ns_ = 0;
};

core::Result<AdvisorSettings> readAdvisorSettings(const service::Config& config) {
  service::Section s = config.section("advisor");
  AdvisorSettings settings;
  core::StopAdvisorConfig& c = settings.advisor;
  c.cruise_speed_mps = s.number("cruise_speed_mps", c.cruise_speed_mps, 0.01, 10);
  c.creep_speed_mps = s.number("creep_speed_mps", c.creep_speed_mps, 0.01, 1);
  c.braking_mps2 = s.number("braking_mps2", c.braking_mps2, 0.01, 5);
  c.reaction_delay_s = s.number("reaction_delay_s", c.reaction_delay_s, 0, 10);
  settings.pose_timeout_s = s.number("pose_timeout_s", settings.pose_timeout_s, 0.05, 10);
  settings.rate_hz = s.number("rate_hz", settings.rate_hz, 1, 1000);
  if (auto done = s.finish(); !done) return done.error();
  if (auto valid = core::validate(c); !valid) {
    return core::Error{"advisor." + valid.error().message};
  }
  return settings;
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-stop-advisor", "the parking-stop advisory of one crane");
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto navigation = service::readNavigationSettings(startup.config());
  if (!navigation) return startup.fail(navigation.error().message);
  auto advisor_settings = readAdvisorSettings(startup.config());
  if (!advisor_settings) return startup.fail(advisor_settings.error().message);
  auto map = service::loadMap(navigation.value());
  if (!map) return startup.fail(map.error().message);
  startup.announce();
  return startup.run([&](dds::Participant& participant) {
    Advisor advisor(startup.settings(), map.value(), advisor_settings.value(), participant);
    dds::WaitSet waitset(participant);
    advisor.attach(waitset);
    startup.signals().notify(waitset);
    service::runLoop(waitset, advisor.status(), [&](const auto&) { advisor.onWake(); });
  });
}
