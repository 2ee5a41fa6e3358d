// monorail: the offline tool. Operator commands (operate/) work on a crane's own files and
// captures: sins, fuse, compare, reprocess, report. Research commands (research/) work on the
// simulator: synth, simulate, paper, stop-trial.
#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace {

using monorail::tool::kExitBadInput;

void addSins(CLI::App& app, monorail::tool::SinsOptions& options) {
  CLI::App* sins = app.add_subcommand("sins", "Strapdown navigation of an IMU file");
  sins->add_option("--imu", options.imu_path, "IMU increments (CSV)")->required();
  sins->add_option("--subsamples", options.subsamples, "sub-samples per update, 1..6")
      ->required()
      ->check(CLI::Range(1, 6));
  sins->add_option("--frame", options.frame, "earth or inertial")
      ->required()
      ->check(CLI::IsMember({"earth", "inertial"}));
  sins->add_option("--init-quat", options.init_quat, "initial q_nb: w,x,y,z")->delimiter(',');
  sins->add_option("--init-lla", options.init_lla, "initial lat_deg,lon_deg,h_m (earth)")
      ->delimiter(',');
  sins->add_option("--init-vel", options.init_vel, "initial velocity, m/s")->delimiter(',');
  auto* align = sins->add_option("--align", options.align_s,
                                 "align on the first SECONDS, standing still (earth)");
  sins->get_option("--init-quat")->excludes(align);
  sins->add_option("--out", options.out_path, "navigation output (CSV)")->required();
}

void addSynth(CLI::App& app, monorail::tool::SynthOptions& options) {
  CLI::App* synth = app.add_subcommand("synth", "Exact IMU increments and truth of a motion");
  synth->add_option("--motion", options.motion, "stationary, eastward or coning")
      ->required()
      ->check(CLI::IsMember({"stationary", "eastward", "coning"}));
  synth->add_option("--seconds", options.seconds, "duration, s")->check(CLI::Range(1e-3, 1e6));
  synth->add_option("--rate", options.rate_hz, "sample rate, Hz")->check(CLI::Range(1.0, 10000.0));
  synth->add_option("--lla", options.lla, "lat_deg,lon_deg,h_m")->delimiter(',');
  synth->add_option("--attitude", options.attitude_deg, "roll,pitch,yaw in deg (stationary)")
      ->delimiter(',');
  synth->add_option("--speed", options.speed_mps, "eastward speed, m/s")
      ->check(CLI::Range(-50.0, 50.0));
  synth->add_option("--cone-angle", options.cone_half_angle_deg, "coning half-angle, deg")
      ->check(CLI::Range(0.0, 45.0));
  synth->add_option("--cone-frequency", options.cone_frequency_hz, "coning frequency, Hz")
      ->check(CLI::Range(0.0, 100.0));
  synth->add_option("--errors", options.errors, "sensor errors: none or paper-fog")
      ->check(CLI::IsMember({"none", "paper-fog"}));
  synth->add_option("--seed", options.seed, "random seed of the sensor noise");
  synth->add_option("--imu-out", options.imu_path, "IMU increments (CSV)")->required();
  synth->add_option("--truth-out", options.truth_path, "truth at every sample (NAV CSV)")
      ->required();
}

void addSimulate(CLI::App& app, monorail::tool::SimulateOptions& options) {
  CLI::App* simulate =
      app.add_subcommand("simulate", "Simulated run of the crane: IMU, RFID, truth");
  simulate->add_option("--scenario", options.scenario_path, "scenario file (TOML)")->required();
  simulate->add_option("--seed", options.seed, "random seed")->required();
  simulate->add_option("--out-dir", options.out_dir, "folder for the output files")->required();
}

void addPaper(CLI::App& app, monorail::tool::PaperOptions& options) {
  CLI::App* paper = app.add_subcommand("paper", "The reference paper's section 4 case, reproduced");
  paper->add_option("--out-dir", options.out_dir, "folder for tables, figures and report")
      ->required();
  paper->add_option("--uniform-seconds", options.uniform_s, "length of the 2 m/s run, s")
      ->check(CLI::Range(10.0, 3600.0));
  paper->add_option("--align-seconds", options.align_s, "standing alignment before it, s")
      ->check(CLI::Range(10.0, 3600.0));
  paper->add_option("--seed", options.seed, "random seed");
}

void addCompare(CLI::App& app, monorail::tool::CompareOptions& options) {
  CLI::App* compare = app.add_subcommand("compare", "Errors of a navigation file against truth");
  compare->add_option("--nav", options.nav_path, "navigation (NAV CSV)")->required();
  compare->add_option("--truth", options.truth_path, "truth (NAV CSV)")->required();
}

void addFuse(CLI::App& app, monorail::tool::FuseOptions& options) {
  CLI::App* fuse =
      app.add_subcommand("fuse", "Track-constrained fusion of an IMU file with RFID tag fixes");
  fuse->add_option("--imu", options.imu_path, "IMU increments (CSV)")->required();
  fuse->add_option("--rfid", options.rfid_path, "RFID reads (CSV)")->required();
  fuse->add_option("--drive", options.drive_path,
                   "crane control's drive: odometer and brakes (CSV, as monorail simulate writes)");
  fuse->add_option("--config", options.config_path,
                   "a crane's configuration (TOML): its [navigation], as the services run it");
  fuse->add_option("--track", options.track_path, "surveyed track (CSV), instead of the file's");
  fuse->add_option("--tags", options.tags_path, "surveyed tags (CSV), instead of the file's");
  fuse->add_option("--init-chainage", options.init_chainage_m, "where the crane stands, m");
  fuse->add_option("--align", options.align_s, "align on the first SECONDS, standing still");
  fuse->add_option("--compensation", options.compensation,
                   "coning and sculling: interpolated (default) or paper")
      ->check(CLI::IsMember({"interpolated", "paper"}));
  fuse->add_option("--subsamples", options.subsamples,
                   "sub-samples per update of the paper's algorithm, 1..6 (default 2)")
      ->check(CLI::Range(1, 6));
  fuse->add_option("--out", options.out_path, "fused solution (CSV)")->required();
  fuse->add_option("--events", options.events_path, "tag fixes and tag events (CSV)");
}

void addStopTrial(CLI::App& app, monorail::tool::StopTrialOptions& options) {
  CLI::App* trial = app.add_subcommand("stop-trial", "Closed-loop parking stops on the simulator");
  trial->add_option("--scenario", options.scenario_path, "scenario file (TOML)")->required();
  trial->add_option("--config", options.config_path,
                    "the crane's configuration (TOML): what its commissioning knows");
  trial->add_option("--runs", options.runs, "number of stops")->check(CLI::Range(1, 100000));
  trial->add_option("--seed", options.seed, "random seed")->required();
  trial->add_option("--tolerance", options.tolerance_m, "stop tolerance, m (default 0.1)")
      ->check(CLI::Range(0.001, 10.0));
  trial
      ->add_option("--parked", options.parked_s,
                   "after each stop, stand parked this long, s (default 0): the parked drift")
      ->check(CLI::Range(0.0, 3600.0));
  trial
      ->add_option("--past-tag", options.past_tag_m,
                   "each target MIN to MAX m past a tag the crane passes (default 10 150)")
      ->expected(2)
      ->check(CLI::Range(1.0, 10000.0));
  trial
      ->add_option("--compensation", options.compensation,
                   "coning and sculling: interpolated (default) or paper")
      ->check(CLI::IsMember({"interpolated", "paper"}));
  trial->add_flag("--without-drive", options.without_drive,
                  "fuse the IMU and the tags alone: crane control's drive not taken");
  trial->add_option("--threads", options.threads, "runs in parallel (default 2)")
      ->check(CLI::Range(1, 64));
  trial->add_option("--summary", options.summary_path, "summary (JSON)")->required();
}

void addReprocess(CLI::App& app, monorail::tool::ReprocessOptions& options) {
  CLI::App* reprocess = app.add_subcommand(
      "reprocess", "The SINS, fusion and advisor run again on a capture's inputs, compared");
  reprocess->add_option("capture", options.capture_path, "capture (MCAP)")->required();
  reprocess->add_option("--config", options.config_path,
                        "the crane's configuration (TOML); default: the one the capture carries");
  reprocess->add_option("--crane", options.crane_id, "crane id, instead of the configuration's");
  reprocess->add_option("--out", options.out_path, "inputs and reprocessed outputs (MCAP)");
  reprocess->add_flag("--check", options.check, "exit 1 unless identical to the recorded outputs");
}

void addReport(CLI::App& app, monorail::tool::ReportOptions& options) {
  CLI::App* report = app.add_subcommand("report", "Plots and a summary of a capture");
  report->add_option("capture", options.capture_path, "capture (MCAP)")->required();
  report->add_option("--out-dir", options.out_dir, "folder for the PNG plots and report.md")
      ->required();
  report->add_option("--crane", options.crane_id, "only this crane");
}

/// The help lists the two kinds of command apart, as the source tree keeps them.
void showInGroups(CLI::App& app) {
  for (const char* name : {"sins", "fuse", "compare", "reprocess", "report"}) {
    app.get_subcommand(name)->group("Operator commands (a crane's files and captures)");
  }
  for (const char* name : {"synth", "simulate", "paper", "stop-trial"}) {
    app.get_subcommand(name)->group("Research commands (the simulator)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"monorail: offline navigation tools of monorail-nav"};
  app.require_subcommand(1);
  monorail::tool::SinsOptions sins;
  monorail::tool::SynthOptions synth;
  monorail::tool::SimulateOptions simulate;
  monorail::tool::PaperOptions paper;
  monorail::tool::CompareOptions compare;
  addSins(app, sins);
  addSynth(app, synth);
  addSimulate(app, simulate);
  addPaper(app, paper);
  addCompare(app, compare);
  monorail::tool::FuseOptions fuse;
  addFuse(app, fuse);
  monorail::tool::StopTrialOptions stop_trial;
  addStopTrial(app, stop_trial);
  monorail::tool::ReprocessOptions reprocess;
  addReprocess(app, reprocess);
  monorail::tool::ReportOptions report;
  addReport(app, report);
  showInGroups(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // Help is a "parse error" with exit code 0; every real one exits with kExitBadInput.
    return app.exit(error) == 0 ? 0 : kExitBadInput;
  }
  if (app.got_subcommand("sins")) return monorail::tool::runSins(sins);
  if (app.got_subcommand("synth")) return monorail::tool::runSynth(synth);
  if (app.got_subcommand("simulate")) return monorail::tool::runSimulate(simulate);
  if (app.got_subcommand("paper")) return monorail::tool::runPaper(paper);
  if (app.got_subcommand("fuse")) return monorail::tool::runFuse(fuse);
  if (app.got_subcommand("stop-trial")) return monorail::tool::runStopTrial(stop_trial);
  if (app.got_subcommand("reprocess")) return monorail::tool::runReprocess(reprocess);
  if (app.got_subcommand("report")) return monorail::tool::runReport(report);
  return monorail::tool::runCompare(compare);
}
