#include "monorail/experiments/stop_trial.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "monorail/navigation/validation.hpp"
#include "monorail/simulation/simulated_crane.hpp"

namespace monorail::experiments {

namespace {

/// A target 10 to 150 m past a tag the crane will pass, and short of the track's end.
navigation::StopTarget drawTarget(const StopTrialConfig& config,
                                  const std::vector<simulation::Tag>& tags, double start_m,
                                  double track_length_m, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<const simulation::Tag*> candidates;
  for (const simulation::Tag& tag : tags) {
    if (tag.surveyed_chainage_m > start_m + 5.0 &&
        tag.surveyed_chainage_m + config.max_past_tag_m < track_length_m - 10.0) {
      candidates.push_back(&tag);
    }
  }
  const simulation::Tag& tag = *candidates[std::min(
      candidates.size() - 1, static_cast<std::size_t>(uniform() * candidates.size()))];
  const double past =
      config.min_past_tag_m + uniform() * (config.max_past_tag_m - config.min_past_tag_m);
  return {"target", tag.surveyed_chainage_m + past, config.tolerance_m};
}

/// A fault that strikes slower than this is not counted: a standing crane's stuck encoder
/// shows only once it moves.
constexpr double kMovingAtFault_mps = 0.1;

/// When the fusion first excluded the odometer after the scenario's drive fault struck the
/// moving crane.
void noteFault(const simulation::DriveUnitConfig& drive, double t_s,
               const simulation::SimulatedCrane& crane, const navigation::FusedState& state,
               StopRunResult& result) {
  if (drive.fault == simulation::DriveFault::kNone || t_s < drive.fault_at_s) return;
  if (crane.truth(drive.fault_at_s).first < kMovingAtFault_mps) return;
  if (!result.fault_detection_s) result.fault_detection_s = -1.0;
  if (*result.fault_detection_s < 0.0 && navigation::excluded(state.odometer)) {
    result.fault_detection_s = navigation::secondsFromNanoseconds(state.t_ns) - drive.fault_at_s;
  }
}

}  // namespace

navigation::Result<navigation::Success> validate(const StopTrialConfig& c) {
  if (auto scenario = validate(c.scenario); !scenario) return scenario;
  for (auto check : {
           navigation::requireInRange("min_past_tag_m", c.min_past_tag_m, 1.0, 10000.0),
           navigation::requireInRange("max_past_tag_m", c.max_past_tag_m, c.min_past_tag_m,
                                      10000.0),
           navigation::requireInRange("tolerance_m", c.tolerance_m, 0.001, 10.0),
       }) {
    if (!check) return check;
  }
  const double length = simulation::TrackGeometry(c.scenario.track).length_m();
  const simulation::TagLayoutConfig& tags = c.scenario.tags;
  const double start = c.scenario.motion.start_chainage_m;
  // Some tag ahead of the start must leave room for the farthest target before the end.
  const double first_ahead =
      tags.first_tag_m +
      std::max(0.0, std::ceil((start + 5.0 - tags.first_tag_m) / tags.spacing_m)) * tags.spacing_m;
  if (first_ahead + c.max_past_tag_m >= length - 10.0) {
    return navigation::Error{"the track is too short: the first tag ahead of the start, at " +
                             std::to_string(first_ahead) + " m, leaves no room for a target " +
                             std::to_string(c.max_past_tag_m) + " m past it before the end at " +
                             std::to_string(length) + " m"};
  }
  if (auto navigator = validate(c.navigator); !navigator) {
    return navigation::Error{"navigator." + navigator.error().message};
  }
  if (auto advisor = validate(c.advisor); !advisor) {
    return navigation::Error{"advisor." + advisor.error().message};
  }
  if (auto driver = validate(c.driver); !driver)
    return navigation::Error{"driver." + driver.error().message};
  return navigation::Success{};
}

std::uint64_t trialRunSeed(std::uint64_t seed, int run) {
  return simulation::streamSeed(seed, 1000 + static_cast<std::uint64_t>(run));
}

navigation::StopTarget trialTarget(const StopTrialConfig& config, std::uint64_t seed, int run) {
  const std::uint64_t run_seed = trialRunSeed(seed, run);
  const double length = simulation::TrackGeometry(config.scenario.track).length_m();
  const std::vector<simulation::Tag> tags = simulation::layTags(
      config.scenario.tags, length,
      simulation::streamSeed(run_seed,
                             static_cast<std::uint64_t>(simulation::CraneStream::kSurvey)));
  return drawTarget(config, tags, config.scenario.motion.start_chainage_m, length,
                    simulation::streamSeed(
                        run_seed, static_cast<std::uint64_t>(simulation::CraneStream::kTarget)));
}

StopRunResult runStop(const StopTrialConfig& config, std::uint64_t seed, int run) {
  const simulation::SimulationScenario& scenario = config.scenario;
  simulation::SimulatedCrane crane(scenario, config.driver, trialRunSeed(seed, run));
  const navigation::TrackMap map = crane.surveyedMap();
  const double start_m = scenario.motion.start_chainage_m;
  const navigation::StopTarget target = trialTarget(config, seed, run);

  navigation::TrackNavigatorConfig navigator_config = config.navigator;
  navigator_config.init_chainage_m = start_m;
  navigator_config.align_s = scenario.motion.start_dwell_s;
  navigation::TrackNavigator navigator(map, navigator_config);
  navigation::StopAdvisor advisor(map, config.advisor);
  advisor.setTarget(target);

  StopRunResult result;
  result.target_m = target.chainage_m;
  std::set<std::string> read_tags;
  std::set<std::string> missed_reported;
  double at_rest_since_s = -1.0;                 ///< negative while the crane moves
  std::optional<navigation::FusedState> parked;  ///< the solution when parking began
  const double end_s = scenario.motion.start_dwell_s + config.max_drive_s;
  for (;;) {
    const simulation::SimulatedCrane::Step step = crane.step();
    const double t_s = navigation::secondsFromNanoseconds(step.imu.t_ns);
    for (const navigation::RfidRead& read : step.reads) {
      read_tags.insert(read.epc);
      navigator.addRead(read);
    }
    for (const navigation::DriveReading& reading : step.drive) navigator.addDrive(reading);
    const auto fused = navigator.addImu(step.imu);
    if (!fused) break;  // an alignment that failed: the run ends where it stands
    for (const navigation::RfidEvent& event : navigator.takeRfidEvents()) {
      if (event.kind == navigation::RfidEvent::Kind::kMissedTag) missed_reported.insert(event.epc);
    }
    for (const navigation::FixRecord& fix : navigator.takeFixRecords()) {
      ++(fix.record.accepted ? result.fixes_accepted : result.fixes_rejected);
    }
    if (!fused.value()) continue;
    const navigation::FusedState& state = *fused.value();
    const navigation::StopAdvisory advisory = advisor.advise(state);
    crane.command(t_s, parked ? 0.0 : advisory.advised_speed_mps);
    result.final_phase = advisory.phase;

    // The truth when the fused state holds: with the interpolated compensation it is a few
    // samples older than the last sample.
    const double truth_m = crane.truth(navigation::secondsFromNanoseconds(state.t_ns)).value;
    const double error = state.chainage_m - truth_m;
    result.along_track_errors_m.push_back(error);
    result.nees_sum += (error / state.sigma_chainage_m) * (error / state.sigma_chainage_m);
    result.interval_holds += std::abs(error) <= 1.96 * state.sigma_chainage_m ? 1 : 0;
    // With integrity lost the solution says not to trust it: its bound is claimed only while
    // it navigates.
    if (state.status == navigation::NavigationStatus::kNavigating) {
      ++result.protected_updates;
      result.protection_holds += std::abs(error) <= state.protection_level_m ? 1 : 0;
    }
    noteFault(scenario.drive, t_s, crane, state, result);
    if (advisory.in_tolerance) {
      result.claimed_in_tolerance = true;
      if (std::abs(truth_m - target.chainage_m) > target.tolerance_m) result.false_claim = true;
    }
    const bool at_rest = crane.truth(t_s).first == 0.0 && t_s > navigator_config.align_s + 1.0;
    if (!at_rest) {
      at_rest_since_s = -1.0;
    } else if (at_rest_since_s < 0.0) {
      at_rest_since_s = t_s;
    }
    const bool settled = at_rest_since_s >= 0.0 && t_s - at_rest_since_s >= config.settle_s &&
                         advisory.advised_speed_mps == 0.0;
    if (settled && !parked) parked = state;
    if (parked) {
      result.parked_drift_m =
          std::max(result.parked_drift_m, std::abs(state.chainage_m - parked->chainage_m));
      result.parked_sigma_growth_m =
          std::max(result.parked_sigma_growth_m, state.sigma_chainage_m - parked->sigma_chainage_m);
      result.parked_standing = state.standing_still;
      if (navigation::secondsFromNanoseconds(state.t_ns - parked->t_ns) >= config.parked_s) break;
    } else if (t_s > end_s) {
      break;
    }
  }
  const double final_m = crane.truth(crane.drivenUntil_s()).value;
  result.final_chainage_m = final_m;
  result.stop_error_m = final_m - target.chainage_m;
  // Tags the antenna went past without a single read.
  const double antenna_end = final_m + scenario.reader.antenna_offset_m;
  for (const simulation::Tag& tag : crane.tags()) {
    const bool passed = tag.true_chainage_m > start_m + scenario.reader.antenna_offset_m &&
                        tag.true_chainage_m + 0.5 * scenario.reader.read_zone_m < antenna_end;
    if (passed && read_tags.count(tag.epc) == 0) {
      ++result.missed_tags_total;
      if (missed_reported.count(tag.epc) != 0) ++result.missed_tags_detected;
    }
  }
  return result;
}

double absoluteQuantile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  for (double& v : values) v = std::abs(v);
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

StopTrialSummary runStopTrial(const StopTrialConfig& config, std::uint64_t seed, int runs,
                              int threads) {
  std::vector<StopRunResult> results(static_cast<std::size_t>(runs));
  std::vector<std::thread> workers;
  for (int w = 0; w < std::max(threads, 1); ++w) {
    workers.emplace_back([&, w] {
      for (int run = w; run < runs; run += std::max(threads, 1)) {
        results[static_cast<std::size_t>(run)] = runStop(config, seed, run);
      }
    });
  }
  for (std::thread& worker : workers) worker.join();

  StopTrialSummary summary;
  std::vector<double> along;
  double nees = 0.0;
  long long interval_holds = 0;
  long long protection_holds = 0;
  long long protected_updates = 0;
  for (const StopRunResult& r : results) {
    protected_updates += r.protected_updates;
    interval_holds += r.interval_holds;
    protection_holds += r.protection_holds;
    summary.parked_drift_max_m = std::max(summary.parked_drift_max_m, r.parked_drift_m);
    summary.parked_standing_runs += r.parked_standing ? 1 : 0;
    summary.parked_sigma_growth_max_m =
        std::max(summary.parked_sigma_growth_max_m, r.parked_sigma_growth_m);
    summary.stop_errors_m.push_back(r.stop_error_m);
    summary.targets_m.push_back(r.target_m);
    along.insert(along.end(), r.along_track_errors_m.begin(), r.along_track_errors_m.end());
    nees += r.nees_sum;
    summary.false_in_tolerance_claims += r.false_claim ? 1 : 0;
    summary.held_in_tolerance += r.claimed_in_tolerance ? 1 : 0;
    summary.missed_tags_detected += r.missed_tags_detected;
    summary.missed_tags_total += r.missed_tags_total;
    summary.fixes_accepted += r.fixes_accepted;
    summary.fixes_rejected += r.fixes_rejected;
    if (r.fault_detection_s) {
      ++summary.faults_struck;
      if (*r.fault_detection_s >= 0.0) {
        ++summary.faults_detected;
        summary.fault_detection_max_s =
            std::max(summary.fault_detection_max_s, *r.fault_detection_s);
      }
    }
  }
  summary.stop_error_p95_m = absoluteQuantile(summary.stop_errors_m, 0.95);
  summary.along_track_error_p95_m = absoluteQuantile(along, 0.95);
  const auto updates = static_cast<double>(along.size());
  summary.nees_mean = along.empty() ? 0.0 : nees / updates;
  summary.interval_coverage = along.empty() ? 0.0 : static_cast<double>(interval_holds) / updates;
  summary.protection_coverage = protected_updates == 0 ? 0.0
                                                       : static_cast<double>(protection_holds) /
                                                             static_cast<double>(protected_updates);
  summary.protection_misses = protected_updates - protection_holds;
  summary.integrity_lost_share =
      along.empty() ? 0.0 : 1.0 - static_cast<double>(protected_updates) / updates;
  return summary;
}

}  // namespace monorail::experiments
