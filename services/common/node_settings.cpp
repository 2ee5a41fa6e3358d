#include "node_settings.hpp"

namespace monorail::service {

navigation::Result<SinsSettings> readSinsSettings(const Config& config,
                                                  const std::string& crane_id) {
  SinsSettings settings;
  auto navigation = readNavigationSettings(config);
  if (!navigation) return navigation.error();
  settings.node.crane_id = crane_id;
  settings.node.navigator = navigation.value().navigator;
  Section s = config.section("sins");
  settings.correction_timeout_s = s.number("correction_timeout_s", 5.0, 0.001, 60.0);
  settings.node.max_bridged_samples =
      static_cast<int>(s.integer("max_bridged_samples", 20, 0, 1000));
  settings.checkpoint_file = config.resolve(s.text("checkpoint_file", ""));
  settings.node.fingerprint = navigationFingerprint(config);
  if (auto done = s.finish(); !done) return done.error();
  return settings;
}

navigation::Result<FusionSettings> readFusionSettings(const Config& config,
                                                      const std::string& crane_id) {
  auto navigation = readNavigationSettings(config);
  if (!navigation) return navigation.error();
  FusionSettings settings{{crane_id, navigation.value().navigator}, {}};
  Section s = config.section("fusion");
  settings.node.restart_sigma_m = s.number("restart_chainage_sigma_m", 10.0, 0.01, 1000.0);
  settings.checkpoint_file = config.resolve(s.text("checkpoint_file", ""));
  settings.node.fingerprint = navigationFingerprint(config);
  if (auto done = s.finish(); !done) return done.error();
  return settings;
}

navigation::Result<AdvisorSettings> readAdvisorSettings(const Config& config,
                                                        const std::string& crane_id) {
  Section s = config.section("advisor");
  AdvisorSettings settings;
  settings.node.crane_id = crane_id;
  navigation::StopAdvisorConfig& c = settings.node.advisor;
  c.cruise_speed_mps = s.number("cruise_speed_mps", c.cruise_speed_mps, 0.01, 10);
  c.creep_speed_mps = s.number("creep_speed_mps", c.creep_speed_mps, 0.01, 1);
  // Crane control's answer to a speed command, as commissioned (the advisor predicts with it).
  navigation::DriverModelConfig& crane = c.crane;
  crane.reaction_delay_s = s.number("reaction_delay_s", crane.reaction_delay_s, 0, 10);
  crane.response_time_s = s.number("response_time_s", crane.response_time_s, 0.05, 30);
  crane.max_deceleration_mps2 =
      s.number("max_deceleration_mps2", crane.max_deceleration_mps2, 0.01, 5);
  crane.max_jerk_mps3 = s.number("max_jerk_mps3", crane.max_jerk_mps3, 0.01, 20);
  c.max_creep_s = s.number("max_creep_s", c.max_creep_s, 1, 3600);
  settings.pose_timeout_s = s.number("pose_timeout_s", settings.pose_timeout_s, 0.05, 10);
  settings.node.rate_hz = s.number("rate_hz", settings.node.rate_hz, 1, 1000);
  if (auto done = s.finish(); !done) return done.error();
  if (auto valid = navigation::validate(c); !valid) {
    return navigation::Error{"advisor." + valid.error().message};
  }
  return settings;
}

}  // namespace monorail::service
