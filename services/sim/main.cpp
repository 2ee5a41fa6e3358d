// monorail-sim: the simulated crane as a process. It publishes what its IMU, RFID reader and
// crane control would (ImuBatch, RfidRead, DriveState) and its truth (CraneTruth), on a simulated
// clock paced at --rate times real time, and drives as crane control would on the StopAdvisory it
// receives, as long as it comes on time: advice made from IMU samples more than
// --max-advice-age seconds of the crane's clock old is no advice, and the crane stands until
// advice is on time again. Before that, once advice is over --supervise-after seconds old, it
// keeps the crane from running past the target the last advice gave. It judges the navigation
// against its truth as it goes, and when the crane has stood still at the end of a stop it
// writes the result and ends.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "../common/startup.hpp"
#include "monorail/adapters/dds/convert.hpp"
#include "monorail/adapters/simulation/scenario_file.hpp"
#include "monorail/adapters/simulation/simulation_csv.hpp"
#include "monorail/adapters/track_files.hpp"
#include "monorail/experiments/stop_trial.hpp"
#include "monorail/simulation/simulated_crane.hpp"

namespace monorail {
namespace {

struct SimOptions {
  std::string scenario_path;
  std::uint64_t seed = 1;
  int run = 0;
  double rate = 1.0;
  int batch = 1;
  double max_seconds = 1200.0;
  double settle_s = 5.0;
  int wait_readers = 1;             ///< of its IMU and RFID topics, before the clock starts
  double max_advice_age_s = 1.0;    ///< of the crane's clock, from the IMU sample advice reflects
  double supervise_after_s = 0.25;  ///< advice this old: keep short of its target (0: never)
  std::string result_path;
};

/// What the navigation got right and wrong, judged against the truth.
struct Evaluation {
  std::optional<navigation::StopTarget> target;
  std::vector<double> along_track_errors_m;
  double nees_sum = 0.0;
  bool claimed = false;
  bool false_claim = false;
  int fixes_accepted = 0;
  int fixes_rejected = 0;
  int missed_reported = 0;
};

class Sim {
 public:
  Sim(const std::string& crane_id, const SimOptions& options,
      const simulation::SimulationScenario& scenario, dds::Participant& participant)
      : crane_id_(crane_id),
        options_(options),
        crane_(scenario, driver_, options.seed),
        dwell_s_(scenario.motion.start_dwell_s),
        imu_(participant, crane_id_),
        reads_(participant, crane_id_),
        drive_(participant, crane_id_),
        truth_(participant, crane_id_),
        advisories_(participant, crane_id_),
        poses_(participant, crane_id_),
        targets_(participant, crane_id_),
        fixes_(participant, crane_id_),
        status_(participant, "monorail-sim", crane_id) {}

  /// Runs until the stop is over, the time is up or `stopping` says so; the final chainage.
  double run(const dds::WaitSet& stopping) {
    status_.setState(monorail_SERVICE_RUNNING);
    waitForReaders(stopping);
    const auto start = std::chrono::steady_clock::now();
    double at_rest_since_s = -1.0;
    bool moved = false;
    for (;;) {
      const simulation::SimulatedCrane::Step step = crane_.step();
      const double t_s = navigation::secondsFromNanoseconds(step.imu.t_ns);
      for (const navigation::RfidRead& read : step.reads) publishRead(read);
      for (const navigation::DriveReading& reading : step.drive) publishDrive(reading);
      if (record_) {
        record_->imu(step.imu);
        for (const navigation::RfidRead& read : step.reads) record_->rfid(read);
        for (const navigation::DriveReading& reading : step.drive) record_->drive(reading);
      }
      batch_.push_back(step.imu);
      if (static_cast<int>(batch_.size()) >= options_.batch) publishBatch();
      if (step.imu.t_ns % 100'000'000 == 0) publishTruth(t_s);
      std::this_thread::sleep_until(start + std::chrono::duration<double>(t_s / options_.rate));
      takeInputs(t_s);
      watchAdviceAge(t_s);
      superviseDistanceToGo(t_s);
      status_.beat();
      // The services may lag the simulated clock (the alignment takes a while to compute), so
      // the stop is over only after the crane has moved.
      moved = moved || crane_.truth(t_s).first != 0.0;
      const bool at_rest = moved && crane_.truth(t_s).first == 0.0 && t_s > dwell_s_ + 1.0;
      at_rest_since_s = !at_rest ? -1.0 : at_rest_since_s < 0.0 ? t_s : at_rest_since_s;
      const bool settled = at_rest_since_s >= 0.0 && t_s - at_rest_since_s >= options_.settle_s &&
                           last_speed_ == 0.0 && evaluation_.target && stopPhase();
      if (settled || t_s > options_.max_seconds || stopping.stopping()) break;
    }
    status_.setState(monorail_SERVICE_STOPPING);
    return crane_.truth(crane_.drivenUntil_s()).value;
  }

  /// A device starts whenever it is switched on; the simulated one waits (10 s at most) until
  /// its readers are there, so that the navigation sees it from the first sample and a run
  /// can be reprocessed and replayed exactly (the SINS and a recorder: two readers).
  void waitForReaders(const dds::WaitSet& stopping) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (imu_.matchedReaders() < options_.wait_readers ||
           reads_.matchedReaders() < options_.wait_readers) {
      if (stopping.stopping()) return;
      if (std::chrono::steady_clock::now() >= until) {
        spdlog::warn("{} readers of ImuBatch and {} of RfidRead after 10 s, {} awaited: starting",
                     imu_.matchedReaders(), reads_.matchedReaders(), options_.wait_readers);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  const Evaluation& evaluation() const { return evaluation_; }
  /// Tags passed without a read, and of those the ones the navigation reported.
  int missedTotal(double final_m) const { return countMissed(final_m, false); }
  int missedDetected(double final_m) const { return countMissed(final_m, true); }
  /// Writes what the crane published (imu.csv, rfid.csv, drive.csv) and the poses it judged
  /// (poses.csv: t,chainage_m,sigma_m,truth_m) into `folder`, for reprocessing offline.
  navigation::Result<navigation::Success> recordInto(const std::string& folder) {
    auto sink = adapters::SimulationCsvSink::create(folder, scenario().drive.enabled);
    if (!sink) return sink.error();
    record_ = std::move(sink).value();
    poses_out_ = std::fopen((folder + "/poses.csv").c_str(), "w");
    if (poses_out_ == nullptr) return navigation::Error{folder + "/poses.csv: cannot write"};
    std::fputs("t,chainage_m,sigma_m,truth_m\n", poses_out_);
    return navigation::Success{};
  }
  navigation::Result<navigation::Success> closeRecord() {
    if (poses_out_ != nullptr) std::fclose(poses_out_);
    return record_ ? record_->close()
                   : navigation::Result<navigation::Success>(navigation::Success{});
  }

 private:
  void publishRead(const navigation::RfidRead& read) {
    read_tags_.insert(read.epc);
    monorail_RfidRead sample;
    dds::toDds(crane_id_, ++read_sequence_, read, sample);
    status_.send(reads_, sample);
  }
  void publishDrive(const navigation::DriveReading& reading) {
    monorail_DriveState sample;
    dds::toDds(crane_id_, ++drive_sequence_, reading, sample);
    status_.send(drive_, sample);
  }
  void publishBatch() {
    monorail_ImuBatch sample;
    dds::toDds(crane_id_, ++batch_sequence_, batch_, monorail_IMU_STATUS_OK, storage_, sample);
    status_.send(imu_, sample);
    batch_.clear();
  }
  void publishTruth(double t_s) {
    const navigation::Jet truth = crane_.truth(t_s);
    monorail_CraneTruth sample{};
    static_cast<void>(dds::copyKey(sample.crane_id, sizeof sample.crane_id, crane_id_, "crane"));
    sample.t_ns = static_cast<std::int64_t>(std::llround(t_s * 1e9));
    sample.chainage_m = truth.value;
    sample.speed_mps = truth.first;
    status_.send(truth_, sample);
  }

  /// Standing still counts as the end of the stop only when the advice is to stop there, not
  /// while the navigation is away (no-pose) or the target is not yet known.
  bool stopPhase() const {
    return last_phase_ == navigation::StopPhase::kStop ||
           last_phase_ == navigation::StopPhase::kHeld ||
           last_phase_ == navigation::StopPhase::kOvershoot;
  }

  /// Crane control's watch of the advice, in its own clock (the IMU's time base): advice that
  /// reflects IMU samples older than max_advice_age_s is late (also when none comes), and the
  /// crane stands until advice is on time again. Each episode is counted. Before
  /// its first pose the advisor says stand, with no IMU time to judge it by.
  void watchAdviceAge(double t_s) {
    const double age_s = t_s - advice_input_s_;
    const bool late = advice_input_s_ > 0.0 && age_s > options_.max_advice_age_s;
    if (late == advice_late_) return;
    advice_late_ = late;
    // Late advice comes and goes while the navigation lags: the first ten episodes and every
    // hundredth are logged, all counted.
    if (late) ++late_advice_episodes_;
    const bool logged = late_advice_episodes_ <= 10 || late_advice_episodes_ % 100 == 0;
    if (late) {
      if (logged) {
        status_.error(fmt::format(
            "advice {:.2f} s old at t {:.2f} s (more than {:.2f} s): standing ({} times so far)",
            age_s, t_s, options_.max_advice_age_s, late_advice_episodes_));
      }
      crane_.command(t_s, 0.0);
    } else {
      if (logged) spdlog::info("advice on time again at t {:.2f} s: following it", t_s);
      supervised_stand_ = false;
      crane_.command(t_s, last_speed_);
    }
  }

  /// Crane control's supervision of the advice it has, in the second before it takes it as
  /// none: the crane goes on at the last speed advised, but never past the target that advice
  /// gave (its distance to go at its pose, less the crane's own travel since). Once the advice
  /// is supervise_after_s old, it stands where standing now comes to rest at that target; fresh
  /// advice releases it. Without it, advice lost just before the braking point ran the crane
  /// half a metre past its target.
  void superviseDistanceToGo(double t_s) {
    if (options_.supervise_after_s <= 0.0 || advice_late_) return;
    const bool fresh = t_s - advice_input_s_ <= options_.supervise_after_s;
    if (supervised_stand_) {
      if (!fresh) return;
      supervised_stand_ = false;
      if (supervised_stands_ <= 10 || supervised_stands_ % 100 == 0) {
        spdlog::info("advice fresh again at t {:.2f} s: following it", t_s);
      }
      crane_.command(t_s, last_speed_);
      return;
    }
    if (fresh || !limit_m_) return;
    const navigation::Jet now = crane_.truth(t_s);
    const double to_limit_m = *limit_m_ - now.value;
    if (to_limit_m > navigation::stoppingDistance_m(driver_, now.first)) return;
    supervised_stand_ = true;
    ++supervised_stands_;
    if (supervised_stands_ <= 10 || supervised_stands_ % 100 == 0) {
      spdlog::warn(
          "advice {:.2f} s old at t {:.2f} s, {:.3f} m before its target: standing so "
          "as not to pass it ({} times so far)",
          t_s - advice_input_s_, t_s, to_limit_m, supervised_stands_);
    }
    crane_.command(t_s, 0.0);
  }

  /// The target an advice drives to, as a chainage of the crane's own travel: its distance to go
  /// from where the crane truly was at the advice's pose. None while it drives to no target.
  void keepLimitOf(const navigation::StopAdvisory& advisory, double t_s) {
    using navigation::StopPhase;
    const bool to_target =
        advisory.phase == StopPhase::kCruise || advisory.phase == StopPhase::kApproach ||
        advisory.phase == StopPhase::kBrake || advisory.phase == StopPhase::kCreep;
    if (!to_target) {
      limit_m_.reset();
      return;
    }
    const double pose_s = std::min(navigation::secondsFromNanoseconds(advisory.t_ns), t_s);
    limit_m_ = crane_.truth(pose_s).value + advisory.distance_to_go_m;
  }

  void takeInputs(double t_s) {
    advisories_.updateStatus(status_.wire);
    advisories_.takeAll([&](const monorail_StopAdvisory& a, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(a.crane_id) != crane_id_) return;
      ++status_.samples_in;
      auto advisory = dds::fromDds(a);
      if (!advisory) return status_.rejected(advisory.error().message);
      last_speed_ = advisory.value().advised_speed_mps;
      if (a.input_t_ns != 0) advice_input_s_ = navigation::secondsFromNanoseconds(a.input_t_ns);
      keepLimitOf(advisory.value(), t_s);
      // Dispatch may end the stop (and the advisor go idle) before the crane has come to rest
      // after an overshoot: the stop's last phase is what the run ended in.
      if (advisory.value().phase != navigation::StopPhase::kIdle)
        last_phase_ = advisory.value().phase;
      if (!advice_late_ && !supervised_stand_) crane_.command(t_s, last_speed_);
      if (advisory.value().in_tolerance && evaluation_.target) {
        evaluation_.claimed = true;
        const double truth_m = crane_.truth(t_s).value;
        if (std::abs(truth_m - evaluation_.target->chainage_m) > evaluation_.target->tolerance_m) {
          evaluation_.false_claim = true;
        }
      }
    });
    poses_.takeAll([&](const monorail_FusedPose& p, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(p.crane_id) != crane_id_) return;
      auto pose = dds::fromDds(p);
      if (!pose || pose.value().status == navigation::NavigationStatus::kAligning) return;
      const double pose_s = navigation::secondsFromNanoseconds(pose.value().t_ns);
      if (pose_s > crane_.drivenUntil_s() || pose.value().sigma_chainage_m <= 0.0) return;
      const double error = pose.value().chainage_m - crane_.truth(pose_s).value;
      evaluation_.along_track_errors_m.push_back(error);
      if (poses_out_) {
        std::fprintf(poses_out_, "%lld,%.6f,%.6f,%.6f\n", static_cast<long long>(pose.value().t_ns),
                     pose.value().chainage_m, pose.value().sigma_chainage_m,
                     crane_.truth(pose_s).value);
      }
      evaluation_.nees_sum += std::pow(error / pose.value().sigma_chainage_m, 2);
    });
    targets_.takeAll([&](const monorail_StopTarget& t, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(t.crane_id) != crane_id_) return;
      if (auto target = dds::fromDds(t)) evaluation_.target = target.value();
    });
    fixes_.takeAll([&](const monorail_RailFix& f, const dds_sample_info_t& info) {
      if (!info.valid_data || std::string(f.crane_id) != crane_id_) return;
      if (f.kind == monorail_FIX_ACCEPTED) ++evaluation_.fixes_accepted;
      if (f.kind == monorail_FIX_REJECTED) ++evaluation_.fixes_rejected;
      if (f.kind == monorail_FIX_MISSED_TAG) missed_reported_.insert(f.epc);
    });
  }

  /// Tags the antenna went past without a single read (and, with `reported`, that the
  /// navigation reported).
  int countMissed(double final_m, bool reported) const {
    const simulation::ReaderConfig& reader = scenario().reader;
    int count = 0;
    for (const simulation::Tag& tag : crane_.tags()) {
      const bool passed =
          tag.true_chainage_m > scenario().motion.start_chainage_m + reader.antenna_offset_m &&
          tag.true_chainage_m + 0.5 * reader.read_zone_m < final_m + reader.antenna_offset_m;
      if (passed && read_tags_.count(tag.epc) == 0 &&
          (!reported || missed_reported_.count(tag.epc) != 0)) {
        ++count;
      }
    }
    return count;
  }
  const simulation::SimulationScenario& scenario() const { return crane_.scenario(); }

  std::string crane_id_;
  SimOptions options_;
  navigation::DriverModelConfig driver_;  ///< crane control's law, as the simulated crane has it
  simulation::SimulatedCrane crane_;
  double dwell_s_;
  dds::Writer<monorail_ImuBatch> imu_;
  dds::Writer<monorail_RfidRead> reads_;
  dds::Writer<monorail_DriveState> drive_;
  dds::Writer<monorail_CraneTruth> truth_;
  dds::Reader<monorail_StopAdvisory> advisories_;
  dds::Reader<monorail_FusedPose> poses_;
  dds::Reader<monorail_StopTarget> targets_;
  dds::Reader<monorail_RailFix> fixes_;
  service::Status status_;
  std::vector<navigation::ImuSample> batch_;
  std::vector<monorail_ImuIncrement> storage_;
  std::uint64_t batch_sequence_ = 0;
  std::uint64_t read_sequence_ = 0;
  std::uint64_t drive_sequence_ = 0;
  double last_speed_ = 0.0;
  double advice_input_s_ = 0.0;  ///< the IMU sample time the last advice reflects
  /// The target of the last advice, in the crane's own travel: where it must not run past.
  std::optional<double> limit_m_;
  bool supervised_stand_ = false;
  int supervised_stands_ = 0;
  bool advice_late_ = false;
  int late_advice_episodes_ = 0;
  navigation::StopPhase last_phase_ = navigation::StopPhase::kIdle;
  Evaluation evaluation_;
  std::set<std::string> read_tags_;
  std::set<std::string> missed_reported_;
  std::unique_ptr<adapters::SimulationCsvSink> record_;
  std::FILE* poses_out_ = nullptr;
};

void writeResult(const std::string& path, const std::string& crane_id, const Sim& sim,
                 double final_m) {
  const Evaluation& e = sim.evaluation();
  std::ofstream out(path);
  const double target = e.target ? e.target->chainage_m : std::nan("");
  const double nees = e.along_track_errors_m.empty()
                          ? 0.0
                          : e.nees_sum / static_cast<double>(e.along_track_errors_m.size());
  out.precision(17);
  out << "{\n  \"crane_id\": \"" << crane_id << "\",\n  \"target_m\": " << target
      << ",\n  \"final_chainage_m\": " << final_m << ",\n  \"stop_error_m\": " << final_m - target
      << ",\n  \"along_track_error_p95_m\": "
      << experiments::absoluteQuantile(e.along_track_errors_m, 0.95)
      << ",\n  \"along_track_samples\": " << e.along_track_errors_m.size()
      << ",\n  \"nees_mean\": " << nees
      << ",\n  \"claimed_in_tolerance\": " << (e.claimed ? "true" : "false")
      << ",\n  \"false_in_tolerance_claims\": " << (e.false_claim ? 1 : 0)
      << ",\n  \"missed_tags_detected\": " << sim.missedDetected(final_m)
      << ",\n  \"missed_tags_total\": " << sim.missedTotal(final_m)
      << ",\n  \"fixes_accepted\": " << e.fixes_accepted
      << ",\n  \"fixes_rejected\": " << e.fixes_rejected << "\n}\n";
}

}  // namespace
}  // namespace monorail

int main(int argc, char** argv) {
  using namespace monorail;
  service::Startup startup("monorail-sim", "a simulated crane with its IMU and RFID reader");
  SimOptions options;
  std::string survey_out;
  std::string record_dir;
  CLI::App& app = startup.app();
  app.add_option("--scenario", options.scenario_path, "scenario file (TOML)")->required();
  app.add_option("--seed", options.seed, "seed of the trial: track, devices, survey");
  app.add_option("--run", options.run, "index of the run in the trial")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--rate", options.rate, "simulated seconds per second")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--batch", options.batch, "IMU samples per ImuBatch")->check(CLI::Range(1, 64));
  app.add_option("--max-seconds", options.max_seconds, "simulated time at most")
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--result", options.result_path, "the stop's result (JSON)");
  app.add_option("--max-advice-age", options.max_advice_age_s,
                 "advice from IMU samples older than this (s of the crane's clock) is none: stand")
      ->check(CLI::Range(0.01, 1e6));
  app.add_option("--supervise-after", options.supervise_after_s,
                 "advice older than this (s) keeps the crane short of its target; 0: never")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--wait-readers", options.wait_readers,
                 "readers of ImuBatch and RfidRead to wait for before starting (10 s at most)")
      ->check(CLI::Range(0, 100));
  app.add_option("--record-dir", record_dir,
                 "write what the crane published and the poses it judged here (CSV)");
  app.add_option("--survey-out", survey_out,
                 "write track.csv and tags.csv of the run here, and end");
  if (!startup.start(argc, argv)) return startup.exitCode();
  auto scenario = adapters::loadScenario(options.scenario_path);
  if (!scenario) return startup.fail(scenario.error().message);
  // The crane of run R of `monorail stop-trial --seed S`.
  options.seed = experiments::trialRunSeed(options.seed, options.run);
  if (!survey_out.empty()) {
    const simulation::SimulatedCrane crane(scenario.value(), navigation::DriverModelConfig{},
                                           options.seed);
    const auto written =
        adapters::writeTrackMap(survey_out + "/track.csv", survey_out + "/tags.csv",
                                crane.surveyedVertices(), crane.surveyedTags());
    return written ? 0 : startup.fail(written.error().message);
  }
  return startup.run([&](dds::Participant& participant) {
    dds::WaitSet waitset(participant);
    startup.signals().notify(waitset);
    Sim sim(startup.settings().crane_id, options, scenario.value(), participant);
    if (!record_dir.empty()) {
      if (auto recording = sim.recordInto(record_dir); !recording) {
        spdlog::error("{}", recording.error().message);
        return;
      }
    }
    const double final_m = sim.run(waitset);
    if (auto closed = sim.closeRecord(); !closed) spdlog::error("{}", closed.error().message);
    spdlog::info("final chainage {:.4f} m", final_m);
    if (!options.result_path.empty()) {
      writeResult(options.result_path, startup.settings().crane_id, sim, final_m);
    }
  });
}
