// monorail-dispatch: the small dispatch client an integrator copies. It sets a StopTarget for a
// crane (transient-local: an advisor that starts later still gets it), prints the advisories
// and poses it receives as they change, and cancels the target (disposes it) on --cancel or
// when it ends. It ends when the crane has been held or stopped at the target for --settle
// seconds of sensor time, or after --seconds of wall time.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "../common/service.hpp"
#include "monorail/adapters/dds/convert.hpp"

int main(int argc, char** argv) {
  using namespace monorail;
  dds::ShutdownSignals signals;
  CLI::App app{"monorail-dispatch: send a crane to a stop and watch it get there"};
  std::string config_path;
  std::string crane_id;
  core::StopTarget target{"stop-1", 0.0, 0.1};
  double seconds = 600.0;
  double settle_s = 5.0;
  bool cancel = false;
  app.add_option("--config", config_path, "configuration file (TOML)")->required();
  app.add_option("--crane", crane_id, "crane id, instead of the file's service.crane_id");
  app.add_option("--target-id", target.id, "the target's id");
  app.add_option("--chainage", target.chainage_m, "where to stop, m")->required();
  app.add_option("--tolerance", target.tolerance_m, "in place within +- this, m")
      ->check(CLI::Range(0.001, 10.0));
  app.add_option("--seconds", seconds, "give up after this long (wall)")
      ->check(CLI::Range(0.1, 1e6));
  app.add_option("--settle", settle_s, "held this long (sensor time) ends it")
      ->check(CLI::Range(0.0, 600.0));
  app.add_flag("--cancel", cancel, "cancel the target instead of setting it");
  CLI11_PARSE(app, argc, argv);
  auto config = service::Config::load(config_path);
  if (!config)
    return std::fprintf(stderr, "monorail-dispatch: %s\n", config.error().message.c_str()), 2;
  auto settings = service::readServiceSettings(config.value());
  if (!settings) {
    std::fprintf(stderr, "monorail-dispatch: %s: %s\n", config_path.c_str(),
                 settings.error().message.c_str());
    return 2;
  }
  if (!crane_id.empty()) settings.value().crane_id = crane_id;
  service::setUpLogging("monorail-dispatch", settings.value().log_level);
  monorail_StopTarget sample;
  if (auto ok = dds::toDds(settings.value().crane_id, target, sample); !ok) {
    return std::fprintf(stderr, "monorail-dispatch: %s\n", ok.error().message.c_str()), 2;
  }
  try {
    dds::Participant participant(settings.value().domain_id, settings.value().dds_config);
    dds::Topic<monorail_StopTarget> target_topic(participant);
    dds::Topic<monorail_StopAdvisory> advisory_topic(participant);
    dds::Writer<monorail_StopTarget> targets(participant, target_topic);
    dds::Reader<monorail_StopAdvisory> advisories(participant, advisory_topic);
    if (cancel) {
      if (const std::string failed = targets.dispose(sample); !failed.empty())
        spdlog::error("{}", failed);
      spdlog::info("cancelled target '{}' of crane '{}'", target.id, settings.value().crane_id);
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let it reach the advisor
      return 0;
    }
    if (const std::string failed = targets.write(sample); !failed.empty()) {
      spdlog::critical("{}", failed);
      return 1;
    }
    spdlog::info("crane '{}': target '{}' at {:.3f} m, tolerance {:.3f} m",
                 settings.value().crane_id, target.id, target.chainage_m, target.tolerance_m);
    dds::WaitSet waitset(participant);
    waitset.attach(advisories.handle());
    signals.notify(waitset);
    dds::StatusCounts counts;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    core::StopPhase phase = core::StopPhase::kIdle;
    std::int64_t settled_since_ns = -1;
    bool done = false;
    while (!waitset.stopping() && !done && std::chrono::steady_clock::now() < give_up) {
      waitset.wait(DDS_MSECS(200));
      advisories.updateStatus(counts);
      advisories.takeAll([&](const monorail_StopAdvisory& a, const dds_sample_info_t& info) {
        if (!info.valid_data || std::string(a.crane_id) != settings.value().crane_id) return;
        auto advisory = dds::fromDds(a);
        if (!advisory || advisory.value().target_id != target.id) return;
        const core::StopAdvisory& adv = advisory.value();
        if (adv.phase != phase) {
          std::printf("%s t %.2f s: %-9s %9.3f m to go, advised %5.2f m/s, confidence %.3f%s\n",
                      settings.value().crane_id.c_str(), core::secondsFromNanoseconds(adv.t_ns),
                      core::toString(adv.phase), adv.distance_to_go_m, adv.advised_speed_mps,
                      adv.confidence, adv.in_tolerance ? ", in tolerance" : "");
          std::fflush(stdout);
          phase = adv.phase;
        }
        const bool at_rest =
            (adv.phase == core::StopPhase::kHeld || adv.phase == core::StopPhase::kStop) &&
            adv.advised_speed_mps == 0.0;
        if (!at_rest)
          settled_since_ns = -1;
        else if (settled_since_ns < 0)
          settled_since_ns = adv.t_ns;
        if (settled_since_ns >= 0 &&
            core::secondsFromNanoseconds(adv.t_ns - settled_since_ns) >= settle_s)
          done = true;
      });
    }
    if (counts.deadlines_missed > 0)
      spdlog::warn("{} advisory deadlines missed", counts.deadlines_missed);
    // The stop is over (or given up): the target goes, so the advisor falls idle.
    if (const std::string failed = targets.dispose(sample); !failed.empty())
      spdlog::error("{}", failed);
    return done ? 0 : 3;
  } catch (const dds::DdsError& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
