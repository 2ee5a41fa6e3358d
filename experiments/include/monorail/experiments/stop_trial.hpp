#pragma once
// Closed-loop parking stops on the simulator: the crane aligns standing, dispatch gives it a
// target 10 to 150 m past a tag, and the driver model follows the stop advisor's speed while
// the navigation fuses the simulated IMU and RFID reader. Each run depends only on the
// scenario, the seed and its index, so runs may go in parallel and still give the same result.
#include <cstdint>
#include <optional>
#include <vector>

#include "monorail/navigation/driver_model.hpp"
#include "monorail/navigation/stop_advisor.hpp"
#include "monorail/navigation/track_navigator.hpp"
#include "monorail/simulation/simulation.hpp"

namespace monorail::experiments {

struct StopTrialConfig {
  simulation::SimulationScenario scenario;  ///< track, crane, IMU, tags and reader; the motion's
                                            ///< start chainage and dwell (the alignment) are used
  double min_past_tag_m = 10.0;
  double max_past_tag_m = 150.0;
  double tolerance_m = 0.1;
  double settle_s = 5.0;       ///< a run ends this long after the crane came to rest
  double max_drive_s = 900.0;  ///< or after this long on the move
  /// Then, with the crane parked (crane control holds it, whatever the advisor says), the run
  /// goes on this long: how far the solution drifts while the cab swings and the crane stands.
  double parked_s = 0.0;
  /// What the crane's commissioning knows (its hang, IMU, reader), never the scenario's crane;
  /// only where the crane stands at the start and how long it aligns come from the scenario.
  navigation::TrackNavigatorConfig navigator;
  navigation::StopAdvisorConfig advisor;  ///< with crane control's answer as commissioned
  navigation::DriverModelConfig driver;
};

navigation::Result<navigation::Success> validate(const StopTrialConfig& config);

struct StopRunResult {
  double target_m = 0.0;
  double final_chainage_m = 0.0;  ///< true, at the end
  double stop_error_m = 0.0;      ///< final true chainage less the target
  navigation::StopPhase final_phase = navigation::StopPhase::kIdle;
  bool claimed_in_tolerance = false;
  bool false_claim = false;                  ///< claimed in tolerance while truly outside it
  std::vector<double> along_track_errors_m;  ///< every fused update on the move and at rest
  double nees_sum = 0.0;                     ///< of the chainage, over those updates
  int interval_holds = 0;     ///< updates whose 95 % interval (1.96 sigma) holds the truth
  int protected_updates = 0;  ///< updates navigating (integrity not lost): a bound claimed
  int protection_holds = 0;   ///< of those, updates whose protection level holds the truth
  /// Parked: how far the chainage moved from where it was when parking began, and how much its
  /// sigma grew.
  double parked_drift_m = 0.0;
  double parked_sigma_growth_m = 0.0;
  bool parked_standing = false;  ///< the fusion found it standing at the end of parking
  int missed_tags_total = 0;     ///< passes in which the reader read nothing
  int missed_tags_detected = 0;  ///< of those, reported by the navigation
  int fixes_accepted = 0;
  int fixes_rejected = 0;
  /// With a drive fault in the scenario that struck while the crane moved: how long after it
  /// the fusion excluded the odometer (negative: never).
  std::optional<double> fault_detection_s;
};

/// The seed of run `run` of the trial with `seed`: the simulated crane's (SimulatedCrane).
std::uint64_t trialRunSeed(std::uint64_t seed, int run);
/// The target of that run: 10 to 150 m past a tag the crane will pass.
navigation::StopTarget trialTarget(const StopTrialConfig& config, std::uint64_t seed, int run);

/// One run (the scenario must be valid), index `run` of the trial with `seed`.
StopRunResult runStop(const StopTrialConfig& config, std::uint64_t seed, int run);

struct StopTrialSummary {
  std::vector<double> targets_m;
  std::vector<double> stop_errors_m;
  double stop_error_p95_m = 0.0;         ///< of the absolute stop errors
  double along_track_error_p95_m = 0.0;  ///< of the absolute errors over all updates
  double nees_mean = 0.0;
  double interval_coverage = 0.0;     ///< share of updates whose 95 % interval holds the truth
  double protection_coverage = 0.0;   ///< share of navigating updates whose bound holds it
  long long protection_misses = 0;    ///< navigating updates whose bound missed the truth
  double integrity_lost_share = 0.0;  ///< share of updates with integrity lost
  double parked_drift_max_m = 0.0;    ///< over the runs
  double parked_sigma_growth_max_m = 0.0;
  int parked_standing_runs = 0;  ///< runs whose parked crane the fusion found standing
  int false_in_tolerance_claims = 0;
  int held_in_tolerance = 0;
  int missed_tags_detected = 0;
  int missed_tags_total = 0;
  int fixes_accepted = 0;
  int fixes_rejected = 0;
  int faults_struck = 0;    ///< runs whose drive fault struck while the crane moved
  int faults_detected = 0;  ///< of those, runs whose fusion excluded the odometer
  double fault_detection_max_s = 0.0;
};

/// Runs 0 .. runs-1 on `threads` threads, and sums them up.
StopTrialSummary runStopTrial(const StopTrialConfig& config, std::uint64_t seed, int runs,
                              int threads);
/// The p-quantile (0..1) of the absolute values, by the nearest rank.
double absoluteQuantile(std::vector<double> values, double p);

}  // namespace monorail::experiments
