// `monorail stop-trial`: closed-loop parking stops on the simulator, summed up in a JSON file.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../../common/node_settings.hpp"
#include "commands.hpp"
#include "monorail/adapters/csv.hpp"
#include "monorail/adapters/simulation/scenario_file.hpp"
#include "monorail/experiments/stop_trial.hpp"

namespace monorail::tool {

namespace {

std::string jsonNumber(double value) {
  std::string text;
  adapters::appendDouble(text, value);
  return text;
}

/// Where the targets lie past a tag: --past-tag, or the trial's own range.
std::vector<double> pastTagRange_m(const StopTrialOptions& options) {
  if (options.past_tag_m.size() == 2) return options.past_tag_m;
  const experiments::StopTrialConfig defaults;
  return {defaults.min_past_tag_m, defaults.max_past_tag_m};
}

std::string jsonList(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ", ";
    text += jsonNumber(values[i]);
  }
  return text + "]";
}

std::string summaryJson(const StopTrialOptions& options, const experiments::StopTrialSummary& s) {
  std::string json = "{\n";
  const auto field = [&](const char* key, const std::string& value, bool last = false) {
    json += "  \"" + std::string(key) + "\": " + value + (last ? "\n" : ",\n");
  };
  field("runs", std::to_string(s.stop_errors_m.size()));
  field("seed", std::to_string(options.seed));
  field("target_m", jsonList(s.targets_m));
  field("stop_error_m", jsonList(s.stop_errors_m));
  field("stop_error_p95_m", jsonNumber(s.stop_error_p95_m));
  field("along_track_error_p95_m", jsonNumber(s.along_track_error_p95_m));
  field("nees_mean", jsonNumber(s.nees_mean));
  field("interval_coverage", jsonNumber(s.interval_coverage));
  field("protection_coverage", jsonNumber(s.protection_coverage));
  field("protection_misses", std::to_string(s.protection_misses));
  field("integrity_lost_share", jsonNumber(s.integrity_lost_share));
  field("parked_s", jsonNumber(options.parked_s));
  field("past_tag_m", jsonList(pastTagRange_m(options)));
  field("parked_drift_max_m", jsonNumber(s.parked_drift_max_m));
  field("parked_sigma_growth_max_m", jsonNumber(s.parked_sigma_growth_max_m));
  field("parked_standing_runs", std::to_string(s.parked_standing_runs));
  field("false_in_tolerance_claims", std::to_string(s.false_in_tolerance_claims));
  field("held_in_tolerance", std::to_string(s.held_in_tolerance));
  field("missed_tags_detected", std::to_string(s.missed_tags_detected));
  field("missed_tags_total", std::to_string(s.missed_tags_total));
  field("fixes_accepted", std::to_string(s.fixes_accepted));
  field("fixes_rejected", std::to_string(s.fixes_rejected));
  field("drive", options.without_drive ? "false" : "true");
  field("drive_faults_struck", std::to_string(s.faults_struck));
  field("drive_faults_detected", std::to_string(s.faults_detected));
  field("drive_fault_detection_max_s", jsonNumber(s.fault_detection_max_s), true);
  return json + "}\n";
}

/// The filter's and the advisor's settings from the crane's configuration, as its services
/// read them; the template's defaults without one.
navigation::Result<navigation::Success> takeCommissioning(const StopTrialOptions& options,
                                                          experiments::StopTrialConfig& config) {
  if (options.config_path) {
    auto file = service::Config::load(*options.config_path);
    if (!file) return file.error();
    auto navigation = service::readNavigationSettings(file.value());
    if (!navigation)
      return navigation::Error{*options.config_path + ": " + navigation.error().message};
    auto advisor = service::readAdvisorSettings(file.value(), "trial");
    if (!advisor) return navigation::Error{*options.config_path + ": " + advisor.error().message};
    config.navigator = navigation.value().navigator;
    config.advisor = advisor.value().node.advisor;
  }
  if (options.compensation) {
    auto named = service::compensationNamed(*options.compensation);
    if (!named) return navigation::Error{"--compensation: " + named.error().message};
    config.navigator.compensation = named.value();
  }
  if (options.without_drive) config.navigator.odometer.enabled = false;
  return navigation::Success{};
}

navigation::Result<experiments::StopTrialSummary> run(const StopTrialOptions& options) {
  auto scenario = adapters::loadScenario(options.scenario_path);
  if (!scenario) return scenario.error();
  experiments::StopTrialConfig config;
  config.scenario = scenario.value();
  config.tolerance_m = options.tolerance_m;
  config.parked_s = options.parked_s;
  const std::vector<double> past_tag_m = pastTagRange_m(options);
  if (past_tag_m[1] < past_tag_m[0]) {
    return navigation::Error{"--past-tag: its MAX lies below its MIN"};
  }
  config.min_past_tag_m = past_tag_m[0];
  config.max_past_tag_m = past_tag_m[1];
  if (auto taken = takeCommissioning(options, config); !taken) return taken.error();
  if (auto valid = experiments::validate(config); !valid) {
    return navigation::Error{options.scenario_path + ": " + valid.error().message};
  }
  // Write the summary where asked before the long run, so that a bad path fails at once.
  std::FILE* probe = std::fopen(options.summary_path.c_str(), "w");
  if (probe == nullptr) {
    return navigation::Error{options.summary_path + ": cannot write the summary"};
  }
  std::fclose(probe);
  const experiments::StopTrialSummary summary =
      experiments::runStopTrial(config, options.seed, options.runs, options.threads);
  std::FILE* file = std::fopen(options.summary_path.c_str(), "w");
  const std::string json = summaryJson(options, summary);
  if (file == nullptr || std::fwrite(json.data(), 1, json.size(), file) != json.size() ||
      std::fclose(file) != 0) {
    return navigation::Error{options.summary_path + ": writing the summary failed"};
  }
  return summary;
}

}  // namespace

int runStopTrial(const StopTrialOptions& options) {
  const auto summary = run(options);
  if (!summary) {
    std::fprintf(stderr, "monorail stop-trial: %s\n", summary.error().message.c_str());
    return kExitBadInput;
  }
  const experiments::StopTrialSummary& s = summary.value();
  std::printf(
      "monorail stop-trial: %d runs; stop error p95 %.4f m; along-track error p95 %.4f m; "
      "NEES %.3f; 95 %% interval holds %.4f, protection level %.6f; %d held in tolerance, %d "
      "false claims; parked drift %.4f m; missed tags %d of %d detected; drive faults %d of %d "
      "detected, within %.2f s; summary in %s\n",
      options.runs, s.stop_error_p95_m, s.along_track_error_p95_m, s.nees_mean, s.interval_coverage,
      s.protection_coverage, s.held_in_tolerance, s.false_in_tolerance_claims, s.parked_drift_max_m,
      s.missed_tags_detected, s.missed_tags_total, s.faults_detected, s.faults_struck,
      s.fault_detection_max_s, options.summary_path.c_str());
  return kExitOk;
}

}  // namespace monorail::tool
