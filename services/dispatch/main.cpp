// monorail-dispatch: the project's own dispatch of one stop (an integrator starts from
// deploy/examples/dispatch-client, on the IDL alone). It sets a StopTarget for a crane
// (transient-local: an advisor that starts later still gets it), prints the advisories it
// receives as their phase changes and every --every seconds of sensor time, and disposes the
// target when the stop is over: held in tolerance or overshot for --settle seconds of sensor
// time, or stopped unconfirmed for --unconfirmed seconds (the crane may still be braking, or
// about to creep on from short of the target); or at --seconds of wall time; or at once with
// --cancel. Exit code 0 when held in
// tolerance, 3 otherwise.
#include <chrono>
#include <cstdio>
#include <thread>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"

namespace monorail {
namespace {

/// Follows the advisories of one target and tells when its stop is over.
class StopWatch {
 public:
  StopWatch(std::string crane_id, std::string target_id, double settle_s, double unconfirmed_s,
            double every_s)
      : crane_id_(std::move(crane_id)),
        target_id_(std::move(target_id)),
        settle_s_(settle_s),
        unconfirmed_s_(unconfirmed_s),
        every_s_(every_s) {}

  void onAdvisory(const navigation::StopAdvisory& advisory) {
    if (advisory.target_id != target_id_) return;
    const bool due = every_s_ > 0.0 &&
                     navigation::secondsFromNanoseconds(advisory.t_ns - printed_ns_) >= every_s_;
    if (advisory.phase != phase_ || due) print(advisory);
    phase_ = advisory.phase;
    const bool final =
        advisory.advised_speed_mps == 0.0 && (advisory.phase == navigation::StopPhase::kHeld ||
                                              advisory.phase == navigation::StopPhase::kOvershoot ||
                                              advisory.phase == navigation::StopPhase::kStop);
    // A phase counts only when it has lasted: the advisor still corrects a stop short of the
    // target once the crane stands.
    if (!final || advisory.phase != final_phase_) final_since_ns_ = advisory.t_ns;
    final_phase_ = final ? advisory.phase : navigation::StopPhase::kIdle;
    const double needed_s =
        advisory.phase == navigation::StopPhase::kStop ? unconfirmed_s_ : settle_s_;
    over_ =
        final && navigation::secondsFromNanoseconds(advisory.t_ns - final_since_ns_) >= needed_s;
  }
  bool over() const { return over_; }
  bool held() const { return over_ && phase_ == navigation::StopPhase::kHeld; }
  navigation::StopPhase phase() const { return phase_; }

 private:
  void print(const navigation::StopAdvisory& a) {
    printed_ns_ = a.t_ns;
    std::printf("%s t %.2f s: %-9s %9.3f m to go, advised %5.2f m/s, confidence %.3f%s\n",
                crane_id_.c_str(), navigation::secondsFromNanoseconds(a.t_ns),
                navigation::toString(a.phase), a.distance_to_go_m, a.advised_speed_mps,
                a.confidence, a.in_tolerance ? ", in tolerance" : "");
    std::fflush(stdout);
  }

  std::string crane_id_;
  std::string target_id_;
  double settle_s_;
  double unconfirmed_s_;
  double every_s_;
  std::int64_t printed_ns_ = 0;
  navigation::StopPhase phase_ = navigation::StopPhase::kIdle;
  navigation::StopPhase final_phase_ = navigation::StopPhase::kIdle;
  std::int64_t final_since_ns_ = 0;
  bool over_ = false;
};

int cancel(dds::Writer<monorail_StopTarget>& targets, const monorail_StopTarget& sample) {
  if (const std::string failed = targets.dispose(sample); !failed.empty()) {
    spdlog::error("{}", failed);
    return 1;
  }
  // Disposing is sent on; give it a moment to reach the advisor before the process ends.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-dispatch", "send a crane to a stop and watch it get there");
  navigation::StopTarget target{"stop-1", 0.0, 0.1};
  double seconds = 600.0;
  double settle_s = 5.0;
  double unconfirmed_s = 30.0;
  double every_s = 10.0;
  bool cancel_only = false;
  CLI::App& app = startup.app();
  app.add_option("--target-id", target.id, "the target's id");
  app.add_option("--chainage", target.chainage_m, "where to stop, m")->required();
  app.add_option("--tolerance", target.tolerance_m, "in place within +- this, m")
      ->check(CLI::Range(0.001, 10.0));
  app.add_option("--seconds", seconds, "give up after this long (wall)")
      ->check(CLI::Range(0.1, 1e6));
  app.add_option("--settle", settle_s, "a final phase this long (sensor time) ends the stop")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--unconfirmed", unconfirmed_s, "stopped unconfirmed this long ends the stop")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--every", every_s, "also print an advisory this often (sensor time), 0: off")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_flag("--cancel", cancel_only, "cancel the target instead of setting it");
  if (!startup.start(argc, argv)) return startup.exitCode();
  const std::string& crane_id = startup.settings().crane_id;
  monorail_StopTarget sample;
  if (auto ok = dds::toDds(crane_id, target, sample); !ok) return startup.fail(ok.error().message);
  bool held = false;
  const int code = startup.run([&](dds::Participant& participant) {
    dds::Writer<monorail_StopTarget> targets(participant, crane_id);
    if (cancel_only) {
      spdlog::info("cancelling target '{}' of crane '{}'", target.id, crane_id);
      static_cast<void>(cancel(targets, sample));
      return;
    }
    dds::Reader<monorail_StopAdvisory> advisories(participant, crane_id);
    if (const std::string failed = targets.write(sample); !failed.empty()) {
      throw dds::DdsError(failed, DDS_RETCODE_ERROR);
    }
    spdlog::info("crane '{}': target '{}' at {:.3f} m, tolerance {:.3f} m", crane_id, target.id,
                 target.chainage_m, target.tolerance_m);
    dds::WaitSet waitset(participant);
    waitset.attach(advisories.handle());
    startup.signals().notify(waitset);
    dds::StatusCounts counts;
    StopWatch watch(crane_id, target.id, settle_s, unconfirmed_s, every_s);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!waitset.stopping() && !watch.over() && std::chrono::steady_clock::now() < give_up) {
      waitset.wait(DDS_MSECS(200));
      advisories.updateStatus(counts);
      advisories.takeAll([&](const monorail_StopAdvisory& a, const dds_sample_info_t& info) {
        if (!info.valid_data || std::string(a.crane_id) != crane_id) return;
        if (auto advisory = dds::fromDds(a)) watch.onAdvisory(advisory.value());
      });
    }
    if (counts.deadlines_missed > 0)
      spdlog::warn("{} advisory deadlines missed", counts.deadlines_missed);
    spdlog::info("stop {}: {}", watch.over() ? "over" : "given up",
                 navigation::toString(watch.phase()));
    held = watch.held();
    static_cast<void>(cancel(targets, sample));
  });
  return code != 0 ? code : (cancel_only || held) ? 0 : 3;
}
