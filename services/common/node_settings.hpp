#pragma once
// The sections of a crane's configuration that the navigation nodes read: the services that
// host them, and `monorail reprocess`, which must run them as the services ran.
#include "../nodes/advisor_node.hpp"
#include "../nodes/fusion_node.hpp"
#include "../nodes/sins_node.hpp"
#include "service.hpp"

namespace monorail::service {

struct SinsSettings {
  nodes::SinsNodeSettings node;
  double correction_timeout_s = 5.0;  ///< wall: how long an update waits for the fusion, s
  std::string checkpoint_file;        ///< empty: none
};
struct FusionSettings {
  nodes::FusionNodeSettings node;
  std::string checkpoint_file;  ///< empty: none
};
struct AdvisorSettings {
  nodes::AdvisorNodeSettings node;
  double pose_timeout_s = 0.5;  ///< wall: no pose this long, advise standing still, s
};

/// [navigation] and [sins].
navigation::Result<SinsSettings> readSinsSettings(const Config& config,
                                                  const std::string& crane_id);
/// [navigation] and [fusion].
navigation::Result<FusionSettings> readFusionSettings(const Config& config,
                                                      const std::string& crane_id);
/// [advisor].
navigation::Result<AdvisorSettings> readAdvisorSettings(const Config& config,
                                                        const std::string& crane_id);

}  // namespace monorail::service
